"""Creating and destroying 10,000 handles of each kind does not grow memory.

Run directly (/usr/bin/python3 tests/python/test_memory.py) to print the measurements.
"""
import gc
import os

import numpy as np

import mofb

CYCLES = 10_000
# Resident-set growth allowed over the measured cycles, after a warm-up (allocator pools,
# caches): 1 MiB, so a leak of 105 bytes or more per cycle fails. Measured growth: 0 to 96 KiB.
TOLERANCE_KIB = 1024


def rss_kib() -> int:
    with open("/proc/self/statm") as f:
        pages = int(f.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") // 1024


def measure(make_and_drop, cycles=CYCLES, warmup=500):
    for _ in range(warmup):
        make_and_drop()
    gc.collect()
    before = rss_kib()
    for _ in range(cycles):
        make_and_drop()
    gc.collect()
    return before, rss_kib()


def cycle_env():
    env = mofb.make("dst-convex")
    env.reset()
    env.step(1)


def cycle_python_env():
    from conftest import Corridor
    env = mofb.Env.from_python(Corridor())
    env.reset()
    env.step(0)


_ENV = mofb.make("dst-convex")
_AGENT = mofb.Agent(_ENV, z_dim=8, f_hidden=16, b_hidden=16, params={"random_steps": 100})
_AGENT.train(_ENV, 300)  # jobs need a trained agent


def cycle_agent():
    agent = mofb.Agent(_ENV, z_dim=8, f_hidden=16, b_hidden=16)
    agent.act([0.0, 0.0], np.ones(8))


def cycle_job():
    job = mofb.Job(_AGENT, _ENV, pool_episodes=1, gaussians=1)
    job.generate_weights(3)
    job.close()


def cycle_error():
    try:
        mofb.make("nope")
    except mofb.NotFoundError:
        pass


KINDS = {"env": cycle_env, "python env": cycle_python_env, "agent": cycle_agent,
         "job": cycle_job, "failed create": cycle_error}


def test_handles_do_not_leak():
    for name, cycle in KINDS.items():
        before, after = measure(cycle)
        assert after - before < TOLERANCE_KIB, f"{name}: RSS grew {after - before} KiB"


if __name__ == "__main__":
    for name, cycle in KINDS.items():
        before, after = measure(cycle)
        print(f"{name:14s} {CYCLES} create/destroy cycles: RSS {before} KiB -> {after} KiB "
              f"({after - before:+d} KiB)")
