#!/usr/bin/env python3
"""mofb-mpi against mofb and mofb-reproduce: the same extraction on 1, 2 and 4 ranks writes the
JSON and CSV that one process writes (the seconds aside), for several environments in one
command, the paper's protocol (per-weight subsets, 3 estimation and 20 evaluation episodes), the
two-stage and the adaptive strategies, a stochastic environment and an agent with continuous
actions; `reproduce discrete` (its protocol, --budget-curve and --harder) on 2 and 3 ranks
writes the results, checkpoints and per-extraction files of one process of `mofb-reproduce
discrete` (the timings aside); a rank that fails ends the run, with a message naming it, instead
of hanging; a failure every rank meets is reported the same way.

  check_mpi_extract.py MOFB MOFB_REPRODUCE MOFB_MPI MPIEXEC WORKDIR
"""
import json
import os
import pathlib
import subprocess
import sys

MOFB, MOFB_REPRODUCE, MOFB_MPI, MPIEXEC = sys.argv[1:5]
WORK = pathlib.Path(sys.argv[5])
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
TIMEOUT = 300  # a hang fails the test instead of blocking ctest


def run(command, **kwargs):
    return subprocess.run(command, env=kwargs.pop("env", ENV), capture_output=True, text=True,
                          timeout=TIMEOUT, **kwargs)


def mpirun(ranks, *args, env=ENV):
    return run([MPIEXEC, "--oversubscribe", "-n", str(ranks), MOFB_MPI, *args], env=env)


def without_seconds(path):
    data = json.loads(path.read_text())
    data.pop("seconds", None)
    return data


def check_case(name, args, envs):
    one = WORK / name / "one"
    one.mkdir(parents=True, exist_ok=True)
    done = run([MOFB, "extract", *args, "--json", str(one / "r.json"), "--csv", str(one / "r.csv"),
                "-q"])
    assert done.returncode == 0, done.stderr
    for ranks in (1, 2, 4):
        out = WORK / name / f"ranks{ranks}"
        out.mkdir(parents=True, exist_ok=True)
        got = mpirun(ranks, "extract", *args, "--json", str(out / "r.json"), "--csv",
                     str(out / "r.csv"), "-q")
        assert got.returncode == 0, f"{name}, {ranks} ranks: {got.stderr}"
        assert got.stdout.count("selected") == len(envs), got.stdout  # only rank 0 prints
        for env in envs:
            tag = f".{env}" if len(envs) > 1 else ""
            a, b = one / f"r{tag}.json", out / f"r{tag}.json"
            assert without_seconds(a) == without_seconds(b), f"{name} {env}: {ranks} ranks' JSON"
            assert (one / f"r{tag}.csv").read_bytes() == (out / f"r{tag}.csv").read_bytes(), \
                f"{name} {env}: {ranks} ranks' CSV"
        print(f"{name}: {ranks} ranks give one process's results")


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if "seconds" not in k}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def check_reproduce(name, args):
    one = WORK / name / "one"
    done = run([MOFB_REPRODUCE, "discrete", *args, "--out", str(one), "--no-plots", "-q"])
    assert done.returncode == 0, done.stderr
    files = sorted(p.relative_to(one) for p in one.rglob("*") if p.is_file())
    for ranks in (2, 3):
        out = WORK / name / f"ranks{ranks}"
        got = mpirun(ranks, "reproduce", "discrete", *args, "--out", str(out), "--no-plots", "-q")
        assert got.returncode == 0, f"{name}, {ranks} ranks: {got.stderr}"
        assert "task 0 (" in got.stderr and "done in" in got.stderr, got.stderr
        assert sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file()) == files
        for f in files:
            if f.suffix == ".json":
                a, b = (json.loads((d / f).read_text()) for d in (one, out))
                assert without_timings(a) == without_timings(b), f"{name}: {f} on {ranks} ranks"
            elif f.suffix == ".md":  # the tables, their seconds columns aside
                timings = 3 if f.name == "results_harder.md" else 2  # pretraining, extraction
                def strip(text):
                    return [line.rsplit("|", timings)[0] for line in text.splitlines()]
                assert strip((one / f).read_text()) == strip((out / f).read_text()), f
        print(f"reproduce {name}: {ranks} ranks write one process's files")


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    agent = WORK / "agent.mofb"
    trained = run([MOFB, "pretrain", "--env", "dst-convex", "--steps", "4000", "--z-dim", "32",
                   "--f-hidden", "64", "--b-hidden", "64", "--set", "random_steps=1000",
                   "-o", str(agent)])
    assert trained.returncode == 0, trained.stderr
    base = ["--agent", str(agent), "--pool-episodes", "32", "--gaussians", "2000"]
    check_case("two-envs", base + ["--env", "dst-convex,dst-concave"],
               ["dst-convex", "dst-concave"])
    check_case("paper", base + ["--env", "dst-convex", "--protocol", "paper"], ["dst-convex"])
    check_case("two-stage", base + ["--env", "dst-convex", "--prescore-horizon", "10"],
               ["dst-convex"])
    check_case("adaptive", ["--agent", str(agent), "--env", "dst-convex", "--strategy",
                            "adaptive", "--search-budget", "40000"], ["dst-convex"])
    # A stochastic environment: estimation means over episodes, fresh evaluation episodes.
    stochastic = WORK / "rg.mofb"
    trained = run([MOFB, "pretrain", "--env", "resource-gathering", "--steps", "3000",
                   "--z-dim", "32", "--f-hidden", "64", "--b-hidden", "64", "--set",
                   "random_steps=1000", "-o", str(stochastic)])
    assert trained.returncode == 0, trained.stderr
    check_case("stochastic", ["--agent", str(stochastic), "--env", "resource-gathering",
                              "--pool-episodes", "16", "--gaussians", "500", "--episodes", "3",
                              "--eval-episodes", "5"], ["resource-gathering"])
    # An agent with continuous actions: its candidates are sharded across ranks in the same
    # chunks, with the pool plus Gaussians and with the adaptive search.
    car = WORK / "car.mofb"
    trained = run([MOFB, "pretrain", "--env", "mo-mountaincarcontinuous", "--steps", "2000",
                   "--z-dim", "16", "--f-hidden", "32", "--b-hidden", "32", "--actor-hidden", "32",
                   "--set", "random_steps=500", "-o", str(car)])
    assert trained.returncode == 0, trained.stderr
    continuous = ["--agent", str(car), "--env", "mo-mountaincarcontinuous", "--horizon", "200",
                  "--pool-episodes", "4", "--gaussians", "300", "--weights", "11"]
    check_case("continuous", continuous, ["mo-mountaincarcontinuous"])
    check_case("continuous-adaptive", continuous + ["--strategy", "adaptive", "--search-budget",
                                                    "30000"], ["mo-mountaincarcontinuous"])
    check_reproduce("protocol", ["--seeds", "2", "--dst-steps", "600", "--ftn-steps", "400",
                                 "--gaussians", "32", "--pool-episodes", "4"])
    check_reproduce("budget-curve", ["--budget-curve", "--seeds", "2", "--dst-steps", "400",
                                     "--ftn-steps", "400", "--budgets", "0,16",
                                     "--curve-pool-episodes", "2"])
    check_reproduce("harder", ["--harder", "--harder-envs", "four-room,resource-gathering",
                               "--seeds", "2", "--harder-steps", "400", "--budgets", "0,16",
                               "--curve-pool-episodes", "2"])
    # One rank fails: the run ends, non-zero, naming it.
    failing = mpirun(2, "extract", *base, "--env", "dst-convex", "-q",
                     env=dict(ENV, MOFB_MPI_FAIL_RANK="1"))
    assert failing.returncode != 0
    assert "mofb-mpi: rank 1 of 2: failing on purpose" in failing.stderr, failing.stderr
    # Every rank fails alike (a missing checkpoint): one message per rank, none hangs.
    missing = mpirun(2, "extract", "--agent", str(WORK / "missing.mofb"), "--env", "dst-convex")
    assert missing.returncode != 0
    assert "of 2:" in missing.stderr and "missing.mofb" in missing.stderr, missing.stderr
    # A missing option stops every rank at parsing, with one usage message.
    usage = mpirun(2, "extract", "--env", "dst-convex")
    assert usage.returncode != 0 and "--agent is required" in usage.stderr + usage.stdout, usage
    print("failures end the run and name the rank")


if __name__ == "__main__":
    main()
