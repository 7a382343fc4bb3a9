#!/usr/bin/env python3
"""Sharded extraction of an expensive environment: Deep Sea Treasure in Python whose step
sleeps 1 ms (a stand-in for a simulator), extracted with mpi4py on 1, 2, 4, ... ranks, against
the model of docs/scaling.md: T(p) = plan + t * (env steps of the slowest of the p shards), with
the plan (the pool's rollouts, which every rank repeats) and t (seconds per rollout step) from
the single-rank run. A sleeping step leaves the CPU free, so ranks
beyond the machine's cores still divide the time, as more machines would.

    bench/mpi_slow_env.py AGENT [--gaussians 256] [--ranks 1,2,4,8]
(it starts `mpirun -n p` on itself for each p; every run must give the single-rank front.)
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "examples" / "python"))

STEP_SECONDS = 1e-3


def rank_main(args):
    from mpi4py import MPI

    import mofb
    from gymnasium_env import DeepSeaTreasure, TimeLimit
    from mpi_extract import evaluate_and_exchange

    class SlowDeepSeaTreasure(DeepSeaTreasure):
        def step(self, action):
            time.sleep(STEP_SECONDS)
            return super().step(action)

    comm = MPI.COMM_WORLD
    agent = mofb.Agent.load(args.agent)
    env = mofb.Env.from_gymnasium(TimeLimit(SlowDeepSeaTreasure(), max_episode_steps=100))
    comm.Barrier()
    start = time.perf_counter()
    job = mofb.Job(agent, env, gaussians=args.gaussians, threads=1)
    job.generate_weights(21)
    job.plan()  # the pool's rollouts, timed alone (planning again below costs nothing more)
    planned = time.perf_counter()
    _, shards = evaluate_and_exchange(job, comm)
    result = job.run()
    seconds = time.perf_counter() - start
    if comm.rank == 0:
        # The env steps of each shard's rollouts (the last column of the exported values):
        # the slowest shard sets the time.
        shard_steps = [float(rows[:, -1].sum()) if len(rows) else 0.0 for _, rows in shards]
        print(json.dumps({"ranks": comm.size, "candidates": result.info["num_candidates"],
                          "env_steps": result.info["env_steps"], "seconds": seconds,
                          "plan_seconds": planned - start, "shard_steps": shard_steps,
                          "front": result.archive_front.tolist()}))


def driver(args):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    rows = []
    for p in [int(r) for r in args.ranks.split(",")]:
        done = subprocess.run(["mpirun", "--oversubscribe", "-n", str(p), sys.executable,
                               __file__, args.agent, "--gaussians", str(args.gaussians),
                               "--rank"], env=env, capture_output=True, text=True, check=True)
        rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
    base = rows[0]
    for r in rows:
        if r["front"] != base["front"] or r["env_steps"] != base["env_steps"]:
            sys.exit(f"{r['ranks']} ranks: not the single rank's results")
    n = base["candidates"]
    # The model's parts from the single-rank run: the plan (the pool, replicated on every
    # rank) and the seconds per rollout step; p ranks take as long as their slowest shard.
    plan = base["plan_seconds"]
    per_step = (base["seconds"] - plan) / sum(base["shard_steps"])
    print(f"{n} candidates, {base['env_steps']} env steps at {STEP_SECONDS * 1e3:.0f} ms each")
    print(f"{'ranks':>5} {'seconds':>8} {'model':>8} {'error':>7} {'speed-up':>8} "
          f"{'efficiency':>10} {'slowest shard / mean':>20}")
    for r in rows:
        p = r["ranks"]
        slowest = max(r["shard_steps"])
        predicted = plan + per_step * slowest
        imbalance = slowest / (sum(r["shard_steps"]) / p)
        print(f"{p:>5} {r['seconds']:>8.2f} {predicted:>8.2f} "
              f"{(predicted - r['seconds']) / r['seconds']:>+7.1%} "
              f"{base['seconds'] / r['seconds']:>8.2f} {base['seconds'] / (p * r['seconds']):>10.2f} "
              f"{imbalance:>20.2f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("agent")
    parser.add_argument("--gaussians", type=int, default=256)
    parser.add_argument("--ranks", default="1,2,4,8")
    parser.add_argument("--rank", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    rank_main(args) if args.rank else driver(args)


if __name__ == "__main__":
    main()
