#!/usr/bin/env python3
"""Scaling of sharded extraction (mofb-mpi): wall time against ranks and candidates, the time
of each phase, and a model fitted to them (docs/scaling.md).

For each number of Gaussian candidates N and of ranks p it runs
    mpirun -n p mofb-mpi extract --agent AGENT --env dst-convex --gaussians N -q
(and `mofb extract` for the single-process reference), the best of --repeat runs, with
MOFB_MPI_TIMINGS=1 so that rank 0 reports its phases: plan (the pool, replicated on every
rank), its own shard of rollouts, the exchange (MPI_Allgatherv), the import and the merged run
(selection, metrics). It then fits

    T(N, p) = startup + pool + g * N + c * N / p + m * N

(g: seconds per candidate to make the candidates, on every rank; c: rollout seconds per
candidate; m: exchange, import and merged run seconds per candidate) to the phase times, and prints each measured point against the
model's prediction, the parallel efficiency T(N, 1) / (p T(N, p)) and predictions for 10^3 to
10^6 candidates on up to 64 ranks for this grid and for an environment whose step costs 1 ms.

    bench/mpi_scaling.py AGENT [--candidates 4096,16384,65536] [--ranks 1,2] [--repeat 3]
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

BUILD = pathlib.Path(__file__).resolve().parent.parent / "build"
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           MOFB_MPI_TIMINGS="1")


def timed(command):
    start = time.perf_counter()
    done = subprocess.run(command, env=ENV, capture_output=True, text=True, check=True)
    return time.perf_counter() - start, done


def extract_args(agent, candidates, out):
    return ["extract", "--agent", agent, "--env", "dst-convex", "--gaussians", str(candidates),
            "--threads", "1", "--json", str(out), "-q"]


def measure(agent, candidates, ranks, repeat, work):
    best = None
    for _ in range(repeat):
        out = work / f"r{ranks}-{candidates}.json"
        if ranks == 0:  # the single-process CLI
            seconds, _ = timed([str(BUILD / "tools/mofb/mofb"), *extract_args(agent, candidates,
                                                                             out)])
            phases = None
        else:
            seconds, done = timed(["mpirun", "--oversubscribe", "-n", str(ranks),
                                   str(BUILD / "tools/mofb-mpi/mofb-mpi"),
                                   *extract_args(agent, candidates, out)])
            phases = json.loads(done.stderr.strip().splitlines()[-1])
        result = json.loads(out.read_text())
        if best is None or seconds < best["wall"]:
            best = {"wall": seconds, "phases": phases, "env_steps": result["env_steps"],
                    "candidates": result["candidates"]}
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("agent")
    parser.add_argument("--candidates", default="4096,16384,65536")
    parser.add_argument("--ranks", default="1,2")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--work", default="build/mpi-scaling")
    args = parser.parse_args()
    work = pathlib.Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    sizes = [int(n) for n in args.candidates.split(",")]
    ranks = [int(p) for p in args.ranks.split(",")]
    rows = {}
    print(f"{'candidates':>10} {'ranks':>5} {'wall s':>8} {'plan':>7} {'shard':>7} "
          f"{'exchange':>8} {'import':>7} {'run':>7} {'env steps':>10} {'efficiency':>10}")
    for n in sizes:
        alone = measure(args.agent, n, 0, args.repeat, work)
        rows[(n, 0)] = alone
        print(f"{n:>10} {'CLI':>5} {alone['wall']:>8.2f} {'':>7} {'':>7} {'':>8} {'':>7} "
              f"{'':>7} {alone['env_steps']:>10}")
        for p in ranks:
            m = measure(args.agent, n, p, args.repeat, work)
            rows[(n, p)] = m
            ph = m["phases"]
            efficiency = alone["wall"] / (p * m["wall"])
            print(f"{n:>10} {p:>5} {m['wall']:>8.2f} {ph['plan']:>7.3f} {ph['shard']:>7.3f} "
                  f"{ph['exchange']:>8.4f} {ph['import']:>7.4f} {ph['run']:>7.3f} "
                  f"{m['env_steps']:>10} {efficiency:>10.2f}")
    fit_and_predict(rows, sizes, ranks)


def least_squares_line(xs, ys):
    """(intercept, slope) of the least-squares line through (xs, ys)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
    return my - slope * mx, slope


def fit_and_predict(rows, sizes, ranks):
    # N: every candidate (the pool's and the Gaussians); the env steps are P (the pool's
    # rollouts) + q N. The rollout cost per candidate from the 1-rank shards, the pool from the
    # plans, the merge from the exchange + import + run phases, the startup (MPI, loading the
    # checkpoint) from what the phases do not explain.
    count = {n: rows[(n, 1)]["candidates"] for n in sizes}
    pool_steps = rows[(sizes[0], 1)]["phases"]["plan_env_steps"]
    _, q = least_squares_line([count[n] for n in sizes],
                              [rows[(n, 1)]["env_steps"] for n in sizes])
    _, c = least_squares_line([count[n] for n in sizes],
                              [rows[(n, 1)]["phases"]["shard"] for n in sizes])
    # The plan: the pool's rollouts, then making the candidates (the Gaussians' draws), which
    # every rank repeats.
    pool, g = least_squares_line([count[n] for n in sizes],
                                 [rows[(n, 1)]["phases"]["plan"] for n in sizes])
    per_rank = [(n, p) for n in sizes for p in ranks]
    _, m = least_squares_line([count[n] for n, _ in per_rank],
                              [sum(rows[k]["phases"][f] for f in ("exchange", "import", "run"))
                               for k in per_rank])
    startup = sum(rows[k]["wall"] - sum(rows[k]["phases"][f] for f in
                                        ("plan", "shard", "exchange", "import", "run"))
                  for k in per_rank) / len(per_rank)

    def model(n, p, cost=c, pool_s=pool):
        return startup + pool_s + g * n + cost * n / p + m * n

    print(f"\nmodel: T(N, p) = {startup:.3f} s startup + {pool:.3f} s pool + {g * 1e6:.2f} us "
          f"x N candidates made + {c * 1e6:.1f} us x N / p rollouts + {m * 1e6:.2f} us x N "
          f"exchange, import and merged run; {q:.1f} env steps per candidate, {pool_steps} in "
          f"the pool")
    print(f"{'candidates':>10} {'ranks':>5} {'measured s':>10} {'model s':>8} {'error':>7}")
    worst = 0.0
    for n, p in per_rank:
        predicted, measured = model(count[n], p), rows[(n, p)]["wall"]
        error = (predicted - measured) / measured
        worst = max(worst, abs(error))
        print(f"{count[n]:>10} {p:>5} {measured:>10.2f} {predicted:>8.2f} {error:>+7.1%}")
    print(f"largest error {worst:.1%}")
    # An environment whose step costs 1 ms: the rollouts and the pool cost their steps.
    slow_c, slow_pool = q * 1e-3, pool_steps * 1e-3
    print("\npredicted seconds (this grid | an environment of 1 ms per step)")
    print(f"{'candidates':>10} " + " ".join(f"{'p = ' + str(p):>17}" for p in (1, 2, 8, 64)))
    for n in (10**3, 10**4, 10**5, 10**6):
        cells = [f"{model(n, p):>7.1f} | {model(n, p, slow_c, slow_pool):>7.0f}"
                 for p in (1, 2, 8, 64)]
        print(f"{n:>10} " + " ".join(f"{cell:>17}" for cell in cells))

if __name__ == "__main__":
    sys.exit(main())
