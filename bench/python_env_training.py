#!/usr/bin/env python3
"""Training throughput through Python environments: env steps/s of online collection with
collection_envs = 1 (one environment, one network pass and one Python call per step) and with
lanes (collection_envs = N: one batched network pass per round, and one Python call per round
for a vectorised environment), next to the built-in dst-convex on the same agent settings.

Two settings: collection alone (update_every so large that no gradient update is taken: what
the environment path costs) and the default training (an update every 2 steps, which then
dominates). Every Python path must train the agent the built-in trains with the same lanes
(compared on Q-values and embeddings of every cell), or the program fails.

Run with Debian's interpreter on a build tree:
  PYTHONPATH=build/python /usr/bin/python3 bench/python_env_training.py [steps]
"""
import pathlib
import sys
import time

import numpy as np

import mofb

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "examples" / "python"))
from gymnasium_env import DeepSeaTreasure, TimeLimit  # noqa: E402
from vector_grid import VectorDeepSeaTreasure  # noqa: E402

CELLS = np.array([[r, c] for r in range(11) for c in range(11)], dtype=float)


def python_dst(clone):
    return mofb.Env.from_gymnasium(TimeLimit(DeepSeaTreasure(), max_episode_steps=100),
                                   clone=clone)


def train(env, steps, lanes, collection_only):
    params = {"random_steps": 1000, "epsilon": 0.2, "collection_envs": lanes}
    if collection_only:
        params["update_every"] = 10**6
    agent = mofb.Agent(env, encoding="one_hot", z_dim=32, f_hidden=64, b_hidden=64, seed=0,
                       params=params)
    start = time.perf_counter()
    agent.train(env, steps)
    seconds = time.perf_counter() - start
    z = agent.embed(CELLS)
    return steps / seconds, (z, agent.q_values(CELLS, z))


def main():
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    print(f"libmofb {mofb.__version__}, {steps} env steps per run (1,000 of them random)")
    print(f"{'environment':<32} {'lanes':>5} {'collection steps/s':>19} {'training steps/s':>17}")
    lanes_of_vector = 64
    rows = [("built-in dst-convex", lambda: mofb.make("dst-convex"), 1),
            ("built-in dst-convex", lambda: mofb.make("dst-convex"), 16),
            ("built-in dst-convex", lambda: mofb.make("dst-convex"), 64),
            ("Python, in place (clone=False)", lambda: python_dst(False), 1),
            ("Python, deep copies", lambda: python_dst(None), 16),
            ("Python, deep copies", lambda: python_dst(None), 64),
            ("Python, vectorised (VectorEnv)",
             lambda: mofb.VectorEnv.from_python(VectorDeepSeaTreasure(lanes_of_vector),
                                                lanes_of_vector, obs_bounds=([0, 0], [10, 10])),
             1),
            ("Python, vectorised (VectorEnv)",
             lambda: mofb.VectorEnv.from_python(VectorDeepSeaTreasure(lanes_of_vector),
                                                lanes_of_vector, obs_bounds=([0, 0], [10, 10])),
             16),
            ("Python, vectorised (VectorEnv)",
             lambda: mofb.VectorEnv.from_python(VectorDeepSeaTreasure(lanes_of_vector),
                                                lanes_of_vector, obs_bounds=([0, 0], [10, 10])),
             64)]
    reference, rates = {}, {}
    for label, make, lanes in rows:
        measured = []
        for collection_only in (True, False):
            rate, outputs = train(make(), steps, lanes, collection_only)
            key = (lanes, collection_only)
            if key not in reference:
                reference[key] = outputs
            elif not all(np.array_equal(a, b) for a, b in zip(outputs, reference[key])):
                sys.exit(f"{label}, {lanes} lanes: the agent differs from the built-in's")
            measured.append(rate)
        rates[(label, lanes)] = measured
        print(f"{label:<32} {lanes:>5} {measured[0]:>19.0f} {measured[1]:>17.0f}")
    base = rates[("Python, in place (clone=False)", 1)]
    for label, lanes in (("Python, deep copies", 64), ("Python, vectorised (VectorEnv)", 64)):
        got = rates[(label, lanes)]
        print(f"{label}, {lanes} lanes / in place: {got[0] / base[0]:.1f}x collecting, "
              f"{got[1] / base[1]:.1f}x training")


if __name__ == "__main__":
    main()
