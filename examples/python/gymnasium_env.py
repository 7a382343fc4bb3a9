#!/usr/bin/python3
"""A Gymnasium-style environment plugged into libmofb with mofb.Env.from_gymnasium.

Deep Sea Treasure written the way MO-Gymnasium writes environments: an observation_space Box
(its bounds let the one-hot encoding work), a Discrete action_space, a reward_space Box, reset
returning (obs, info), step returning the 5-tuple, and a TimeLimit wrapper for the step limit.
The spaces and the wrapper are minimal stand-ins so that the example needs neither Gymnasium
nor MO-Gymnasium; mo_gymnasium.make("deep-sea-treasure-v0") plugs in the same way.

The program reads the spec from the object, extracts with one agent through the Python
environment and through the built-in dst-convex, and checks that both give the same fronts
(same agent, candidates and seed), printing each path's env steps per second.

    /usr/bin/python3 examples/python/gymnasium_env.py [--steps 20000] [--gaussians 1024]
"""
import argparse
import time

import numpy as np

import mofb


class Box:
    """gymnasium.spaces.Box's attributes that from_gymnasium reads."""

    def __init__(self, low, high, shape, dtype=np.float32):
        self.low = np.full(shape, low, dtype=dtype)
        self.high = np.full(shape, high, dtype=dtype)
        self.shape = shape


class Discrete:
    """gymnasium.spaces.Discrete's attributes: n actions from `start`."""

    def __init__(self, n, start=0):
        self.n, self.start = n, start


class TimeLimit:
    """gymnasium.wrappers.TimeLimit: truncates after max_episode_steps steps."""

    def __init__(self, env, max_episode_steps):
        self.env, self._max_episode_steps, self._steps = env, max_episode_steps, 0

    @property
    def unwrapped(self):
        return self.env

    def reset(self, seed=None, options=None):
        self._steps = 0
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._steps += 1
        return obs, reward, terminated, truncated or self._steps >= self._max_episode_steps, info


class DeepSeaTreasure:
    """MO-Gymnasium's deep-sea-treasure-v0 (DEFAULT_MAP, convex treasure values): a submarine
    starts at the top left; up, down, left, right; treasures end the episode; reward
    (treasure, -1 per step)."""

    LAYOUT = ["...........", "T..........", "#T.........", "##T........", "###TTT.....",
              "######.....", "######.....", "######TT...", "########...", "########T..",
              "#########T."]
    VALUES = [0.7, 8.2, 11.5, 14.0, 15.1, 16.1, 19.6, 20.3, 22.4, 23.7]  # by column
    MOVES = [(-1, 0), (1, 0), (0, -1), (0, 1)]

    def __init__(self):
        self.observation_space = Box(0, 10, (2,))
        self.action_space = Discrete(4)
        # float64 rewards (MO-Gymnasium's are float32), so that the returns equal the built-in's
        self.reward_space = Box([0.0, -1.0], [23.7, -1.0], (2,), dtype=np.float64)
        self.position = (0, 0)

    @property
    def unwrapped(self):
        return self

    def reset(self, seed=None, options=None):
        self.position = (0, 0)
        return np.array(self.position, dtype=np.float32), {}

    def step(self, action):
        row, col = self.position[0] + self.MOVES[action][0], self.position[1] + self.MOVES[action][1]
        if 0 <= row < 11 and 0 <= col < 11 and self.LAYOUT[row][col] != "#":
            self.position = (row, col)
        row, col = self.position
        treasure = self.VALUES[col] if self.LAYOUT[row][col] == "T" else 0.0
        obs = np.array(self.position, dtype=np.float32)
        return obs, np.array([treasure, -1.0]), treasure != 0.0, False, {}


def extract(agent, env, gaussians):
    start = time.perf_counter()
    result = mofb.extract(agent, env, weights=21, utility="chebyshev", pool_episodes=32,
                          gaussians=gaussians)
    return result, result.info["env_steps"] / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=20000, help="pretraining env steps")
    parser.add_argument("--gaussians", type=int, default=1024, help="Gaussian candidates")
    args = parser.parse_args()

    env = mofb.Env.from_gymnasium(TimeLimit(DeepSeaTreasure(), max_episode_steps=100),
                                  name="python-dst", objective_names=("treasure", "time"))
    low, high = env.observation_bounds
    print(f"from_gymnasium: {env!r}; observation bounds {low.tolist()} .. {high.tolist()}; "
          f"clonable: {env.has_clone}")
    builtin = mofb.make("dst-convex")
    agent = mofb.Agent(builtin, encoding="one_hot", z_dim=32, f_hidden=64, b_hidden=64, seed=0)
    agent.train(builtin, args.steps)
    through_python, python_rate = extract(agent, env, args.gaussians)
    through_builtin, builtin_rate = extract(agent, builtin, args.gaussians)
    same = (through_python.archive_front.tolist() == through_builtin.archive_front.tolist() and
            through_python.selected_front.tolist() == through_builtin.selected_front.tolist())
    print(f"selected front through the Python environment: "
          f"{[tuple(p) for p in through_python.selected_front.tolist()]}")
    print(f"env steps/s: Python {python_rate:.0f}, built-in {builtin_rate:.0f}")
    print("the same fronts through both" if same else "the fronts DIFFER")
    return 0 if same else 1


if __name__ == "__main__":
    raise SystemExit(main())
