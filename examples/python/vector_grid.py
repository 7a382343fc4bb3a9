#!/usr/bin/python3
"""A numpy-vectorised environment: Deep Sea Treasure for many copies at once.

VectorDeepSeaTreasure keeps every copy's position in arrays and steps any subset of its lanes
in one call (reset(seeds, lanes), step(actions, lanes)). mofb.VectorEnv.from_python makes it a
mofb.Env whose copies are lanes, so an extraction steps a whole chunk of candidates with one
numpy call per step. The program extracts with one agent through it and through the built-in
dst-convex, checks that both give the same fronts, and prints each path's env steps/s.

    /usr/bin/python3 examples/python/vector_grid.py [--steps 20000] [--gaussians 4096]
"""
import argparse
import time

import numpy as np

import mofb

LAYOUT = ["...........", "T..........", "#T.........", "##T........", "###TTT.....",
          "######.....", "######.....", "######TT...", "########...", "########T..",
          "#########T."]
VALUES = [0.7, 8.2, 11.5, 14.0, 15.1, 16.1, 19.6, 20.3, 22.4, 23.7]  # by column
ROCK = np.array([[c == "#" for c in row] for row in LAYOUT])
TREASURE = np.zeros((11, 11))
for r, row in enumerate(LAYOUT):
    for c, cell in enumerate(row):
        if cell == "T":
            TREASURE[r, c] = VALUES[c]
MOVES = np.array([(-1, 0), (1, 0), (0, -1), (0, 1)])  # up, down, left, right


class VectorDeepSeaTreasure:
    """num_envs copies of MO-Gymnasium's deep-sea-treasure-v0 (convex values), as arrays."""

    obs_dim, num_actions, reward_dim, max_steps = 2, 4, 2, 100
    objective_names = ("treasure", "time")
    name = "vector-dst"

    def __init__(self, num_envs):
        self.position = np.zeros((num_envs, 2), dtype=np.int64)

    def reset(self, seeds, lanes):
        self.position[lanes] = 0
        return self.position[lanes].astype(np.float64)

    def step(self, actions, lanes):
        target = self.position[lanes] + MOVES[actions]
        inside = ((target >= 0) & (target < 11)).all(axis=1)
        clipped = np.clip(target, 0, 10)
        allowed = inside & ~ROCK[clipped[:, 0], clipped[:, 1]]
        moved = np.where(allowed[:, None], target, self.position[lanes])
        self.position[lanes] = moved
        treasure = TREASURE[moved[:, 0], moved[:, 1]]
        rewards = np.stack([treasure, -np.ones(len(lanes))], axis=1)
        return moved.astype(np.float64), rewards, treasure != 0.0, np.zeros(len(lanes), bool)


def extract(agent, env, gaussians):
    start = time.perf_counter()
    result = mofb.extract(agent, env, weights=21, utility="chebyshev", pool_episodes=32,
                          gaussians=gaussians)
    return result, result.info["env_steps"] / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=20000, help="pretraining env steps")
    parser.add_argument("--gaussians", type=int, default=4096, help="Gaussian candidates")
    args = parser.parse_args()
    env = mofb.VectorEnv.from_python(VectorDeepSeaTreasure(512), 512,
                                     obs_bounds=([0, 0], [10, 10]))
    builtin = mofb.make("dst-convex")
    agent = mofb.Agent(builtin, encoding="one_hot", z_dim=32, f_hidden=64, b_hidden=64, seed=0)
    agent.train(builtin, args.steps)
    through_vector, vector_rate = extract(agent, env, args.gaussians)
    through_builtin, builtin_rate = extract(agent, builtin, args.gaussians)
    same = (through_vector.archive_front.tolist() == through_builtin.archive_front.tolist() and
            through_vector.selected_front.tolist() == through_builtin.selected_front.tolist())
    print(f"selected front through the vectorised environment: "
          f"{[tuple(p) for p in through_vector.selected_front.tolist()]}")
    print(f"env steps/s: vectorised Python {vector_rate:.0f}, built-in {builtin_rate:.0f}")
    print("the same fronts through both" if same else "the fronts DIFFER")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
