#!/usr/bin/env python3
"""Extraction throughput through a Python environment: env steps/s of one extraction over
Deep Sea Treasure written in plain Python, stepped in place (clone=False: one candidate after
another, one network pass per step) and as deep copies (the default: lockstep chunks, one
batched pass per step) on 1 and 2 threads, next to the built-in dst-convex on the same agent,
candidates and seed. Every run must give the built-in's fronts, or the program fails.

Run with Debian's interpreter on a build tree:
  PYTHONPATH=build/python /usr/bin/python3 bench/python_env_throughput.py [gaussians]
"""
import sys
import time

import numpy as np

import mofb

# MO-Gymnasium's Deep Sea Treasure (DEFAULT_MAP): '#' rock, 'T' a treasure (convex values, in
# column order), '.' sea.
LAYOUT = ["...........", "T..........", "#T.........", "##T........", "###TTT.....", "######.....",
          "######.....", "######TT...", "########...", "########T..", "#########T."]
VALUES = [0.7, 8.2, 11.5, 14.0, 15.1, 16.1, 19.6, 20.3, 22.4, 23.7]
MOVES = [(-1, 0), (1, 0), (0, -1), (0, 1)]  # up, down, left, right


class PythonDeepSeaTreasure:
    """The built-in dst-convex's dynamics in Python (obs [row, col]; reward [treasure, -1])."""

    obs_dim, num_actions, reward_dim, max_steps = 2, 4, 2, 100
    objective_names = ("treasure", "time")
    name = "python-dst"

    def __init__(self):
        self.row = self.col = 0

    def reset(self, seed=None):
        self.row = self.col = 0
        return np.array([0.0, 0.0]), {}

    def step(self, action):
        d_row, d_col = MOVES[action]
        row, col = self.row + d_row, self.col + d_col
        if 0 <= row < len(LAYOUT) and 0 <= col < len(LAYOUT[0]) and LAYOUT[row][col] != "#":
            self.row, self.col = row, col
        treasure = VALUES[self.col] if LAYOUT[self.row][self.col] == "T" else 0.0
        return (np.array([float(self.row), float(self.col)]), np.array([treasure, -1.0]),
                treasure != 0.0, False, {})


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
    plain = mofb.Env.from_python(PythonDeepSeaTreasure(), clone=False)
    cloned = mofb.Env.from_python(PythonDeepSeaTreasure())
    rows += [("Python, in place (clone=False)", plain, 1), ("Python, deep copies", cloned, 1),
             ("Python, deep copies", cloned, 2)]
    rates = {}
    for label, env, threads in rows:
        result, rate, seconds = run(agent, env, gaussians, threads)
        if result.archive_front.tolist() != expected.archive_front.tolist():
            sys.exit(f"{label}: the front differs from the built-in's")
        rates[(label, threads)] = rate
        print(f"{label:<34} {threads:>7} {result.info['env_steps']:>10} {seconds:>8.2f} "
              f"{rate:>10.0f}")
    in_place = rates[("Python, in place (clone=False)", 1)]
    print(f"deep copies / in place: {rates[('Python, deep copies', 1)] / in_place:.1f}x on 1 "
          f"thread, {rates[('Python, deep copies', 2)] / in_place:.1f}x on 2; the built-in is "
          f"{builtin_rate / rates[('Python, deep copies', 1)]:.1f}x the copies' rate on 1 thread")


if __name__ == "__main__":
    main()
