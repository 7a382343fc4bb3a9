#!/usr/bin/python3
"""Sharded extraction with mpi4py: every rank rolls out its share of the candidates.

Every rank pretrains the same agent (the same seed gives the same networks everywhere) or loads
it, builds the same job, plans it (Job.plan: the same list of candidates on every rank), rolls
out its shard (Job.shard_range, Job.evaluate_range), and the ranks exchange their returns
(Job.export_range, comm.allgather, Job.import_range). Every rank then runs the job on the merged
cache and gets the front one process gets alone; rank 0 prints it, and with --check also runs
the job alone and confirms that the fronts, selections and env steps are the same.

    mpirun -n 2 /usr/bin/python3 examples/python/mpi_extract.py [--steps 6000] [--check]
"""
import argparse
import time

import numpy as np
from mpi4py import MPI

import mofb


def make_job(agent, env, gaussians):
    job = mofb.Job(agent, env, pool_episodes=32, gaussians=gaussians)
    job.generate_weights(21)
    return job


def evaluate_and_exchange(job, comm):
    """Plans the job, rolls out this rank's shard and imports every other rank's. Returns the
    plan and every shard's (first, rows)."""
    plan = job.plan()
    first, count = job.shard_range(comm.rank, comm.size)
    job.evaluate_range(first, count)
    shards = comm.allgather((first, job.export_range(first, count)))
    for rank, (start, rows) in enumerate(shards):
        if rank != comm.rank and len(rows):
            job.import_range(start, rows)
    return plan, shards


def sharded_run(job, comm):
    plan, _ = evaluate_and_exchange(job, comm)
    return plan, job.run()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=6000, help="pretraining env steps")
    parser.add_argument("--gaussians", type=int, default=4096, help="Gaussian candidates")
    parser.add_argument("--check", action="store_true", help="rank 0 also runs the job alone")
    args = parser.parse_args()
    comm = MPI.COMM_WORLD
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=32, f_hidden=64, b_hidden=64, seed=0,
                       params={"random_steps": 1000})
    agent.train(env, args.steps)

    start = time.perf_counter()
    plan, result = sharded_run(make_job(agent, env, args.gaussians), comm)
    seconds = time.perf_counter() - start
    if comm.rank != 0:
        return
    print(f"{comm.size} ranks, {plan['candidates']} candidates in chunks of "
          f"{plan['chunk_size']}: {seconds:.2f} s")
    print(f"selected front ({len(result.selected_front)} points): "
          + " ".join(f"({t:.1f}, {s:.0f})" for t, s in result.selected_front))
    print(f"recovered {result.recovered} of the {len(result.reference_front)} Pareto-optimal "
          f"treasures, {result.info['env_steps']} env steps")
    if args.check:
        alone = make_job(agent, env, args.gaussians).run()
        same = (np.array_equal(alone.selected_front, result.selected_front)
                and np.array_equal(alone.archive_front, result.archive_front)
                and np.array_equal(alone.latents, result.latents)
                and alone.info["env_steps"] == result.info["env_steps"])
        print("the same results as one process alone" if same else "DIFFERENT from one process")
        if not same:
            raise SystemExit(1)


if __name__ == "__main__":
    main()
