#!/usr/bin/env python3
"""Extraction throughput through a Python environment: env steps/s of one extraction over
Deep Sea Treasure written in plain Python (examples/python/gymnasium_env.py, through
mofb.Env.from_gymnasium), stepped in place (clone=False: one candidate after
another, one network pass per step) and as deep copies (the default: lockstep chunks, one
batched pass per step), and written with numpy for many copies at once
(examples/python/vector_grid.py, through mofb.VectorEnv: one Python call per chunk and step),
on 1 and 2 threads, next to the built-in dst-convex on the same agent,
candidates and seed. Every run must give the built-in's fronts, or the program fails.

Run with Debian's interpreter on a build tree:
  PYTHONPATH=build/python /usr/bin/python3 bench/python_env_throughput.py [gaussians]
"""
import pathlib
import sys
import time


import mofb

# The Python Deep Sea Treasure of the Gymnasium example (its dynamics are dst-convex's).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "examples" / "python"))
from gymnasium_env import DeepSeaTreasure, TimeLimit  # noqa: E402
from vector_grid import VectorDeepSeaTreasure  # noqa: E402


def python_dst(clone):
    return mofb.Env.from_gymnasium(TimeLimit(DeepSeaTreasure(), max_episode_steps=100),
                                   clone=clone)


def run(agent, env, gaussians, threads):
    start = time.perf_counter()
    result = mofb.extract(agent, env, weights=21, utility="chebyshev", pool_episodes=32,
                          gaussians=gaussians, threads=threads)
    seconds = time.perf_counter() - start
    return result, result.info["env_steps"] / seconds, seconds


def main():
    gaussians = int(sys.argv[1]) if len(sys.argv) > 1 else 1024
    builtin = mofb.make("dst-convex")
    agent = mofb.Agent(builtin, encoding="raw", z_dim=32, f_hidden=64, b_hidden=64, seed=0,
                       params={"random_steps": 1000})
    agent.train(builtin, 5000)
    expected, builtin_rate, _ = run(agent, builtin, gaussians, 1)
    print(f"libmofb {mofb.__version__}, {gaussians} Gaussian candidates + the pool, 21 weights")
    print(f"{'environment':<34} {'threads':>7} {'env steps':>10} {'seconds':>8} {'steps/s':>10}")
    rows = [("built-in dst-convex", builtin, 1), ("built-in dst-convex", builtin, 2)]
    plain, cloned = python_dst(clone=False), python_dst(clone=None)
    vector = mofb.VectorEnv.from_python(VectorDeepSeaTreasure(600), 600,
                                        obs_bounds=([0, 0], [10, 10]))
    rows += [("Python, in place (clone=False)", plain, 1), ("Python, deep copies", cloned, 1),
             ("Python, deep copies", cloned, 2), ("Python, vectorised (VectorEnv)", vector, 1),
             ("Python, vectorised (VectorEnv)", vector, 2)]
    rates = {}
    for label, env, threads in rows:
        result, rate, seconds = run(agent, env, gaussians, threads)
        if result.archive_front.tolist() != expected.archive_front.tolist():
            sys.exit(f"{label}: the front differs from the built-in's")
        rates[(label, threads)] = rate
        print(f"{label:<34} {threads:>7} {result.info['env_steps']:>10} {seconds:>8.2f} "
              f"{rate:>10.0f}")
    in_place = rates[("Python, in place (clone=False)", 1)]
    for label in ("Python, deep copies", "Python, vectorised (VectorEnv)"):
        print(f"{label} / in place: {rates[(label, 1)] / in_place:.1f}x on 1 thread, "
              f"{rates[(label, 2)] / in_place:.1f}x on 2")
    print(f"the built-in on 1 thread is {builtin_rate / rates[('Python, vectorised (VectorEnv)', 1)]:.1f}x "
          f"the vectorised rate")


if __name__ == "__main__":
    main()
