#!/usr/bin/python3
"""A multi-objective environment written in Python, pretrained and extracted with libmofb.

The "orchard": a picker walks along a row of trees, one step per hour. Each tree bears apples
(objective 0) and pears (objective 1) in different amounts; picking ends the day. Walking costs
hours (objective 2), which this example leaves out of the preferences by extracting over
objectives 0 and 1: the Pareto front is then the trees no other tree beats on both fruits.

    /usr/bin/python3 examples/python/custom_env.py [--steps 6000]

The environment follows Gymnasium's conventions (reset(seed=...) -> (obs, info); step(action)
-> (obs, reward vector, terminated, truncated, info)), so an MO-Gymnasium environment with a
discrete action space plugs in the same way.
"""
import argparse

import numpy as np

import mofb

TREES = [(1, 9), (3, 8), (2, 2), (6, 6), (4, 3), (8, 3), (9, 1)]  # (apples, pears)


class Orchard:
    """Actions: 0 walks to the next tree, 1 picks the current one."""

    obs_dim = 1
    num_actions = 2
    reward_dim = 3
    max_steps = 3 * len(TREES)
    objective_names = ("apples", "pears", "hours")

    def __init__(self) -> None:
        self.tree = 0

    def reset(self, seed=None, options=None):
        self.tree = 0
        return np.array([0.0]), {}

    def step(self, action):
        reward = np.zeros(3)
        terminated = False
        if action == 0 and self.tree < len(TREES) - 1:
            self.tree += 1
            reward[2] = -1.0
        elif action == 1:
            reward[0], reward[1] = TREES[self.tree]
            terminated = True
        return np.array([self.tree / (len(TREES) - 1)]), reward, terminated, False, {}


def pareto_trees():
    points = np.array(TREES, dtype=float)
    return mofb.pareto.nondominated(points)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=6000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = mofb.Env.from_python(Orchard(), name="orchard")
    print(env)
    agent = mofb.Agent(env, encoding="raw", z_dim=32, f_hidden=64, b_hidden=64, seed=args.seed,
                       params={"random_steps": 1000})
    agent.train(env, args.steps)
    print(f"pretrained: {agent}")

    result = mofb.extract(agent, env, objectives=[0, 1], weights=21, utility="chebyshev",
                          pool_episodes=32, gaussians=1024, seed=args.seed)
    front = result.selected_front
    optimal = {tuple(p) for p in pareto_trees()}
    print(f"selected front over (apples, pears): {len(front)} points")
    for apples, pears in front:
        print(f"  apples {apples:2.0f}  pears {pears:2.0f}  "
              f"{'Pareto-optimal' if (apples, pears) in optimal else ''}")
    found = sum(tuple(p) in optimal for p in front)
    print(f"recovered {found} of the {len(optimal)} Pareto-optimal trees")


if __name__ == "__main__":
    main()
