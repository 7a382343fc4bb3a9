"""Shared fixtures of the Python suite. Run through ctest (tests/python/CMakeLists.txt), which
sets PYTHONPATH to the build tree's package and MOFB_CLI / MOFB_SOURCE_DIR."""
import os
import pathlib

import numpy as np
import pytest

import mofb

SOURCE_DIR = pathlib.Path(os.environ.get("MOFB_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
REFDATA = SOURCE_DIR / "tests" / "data" / "refdata"


def small_agent(env, seed=0, steps=3000, encoding="scaled"):
    """A quickly pretrained agent (z 16, hidden 32), enough for end-to-end checks."""
    agent = mofb.Agent(env, encoding=encoding, z_dim=16, f_hidden=32, b_hidden=32, seed=seed,
                       params={"batch_size": 32, "random_steps": 500})
    agent.train(env, steps)
    return agent


@pytest.fixture(scope="session")
def dst_agent():
    env = mofb.make("dst-convex")
    return small_agent(env, seed=1, steps=4000)


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("MOFB_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("MOFB_CLI is not set (run through ctest)")
    return path


class Corridor:
    """A tiny Gymnasium-style environment: 5 cells, 0 = left, 1 = right; the left end pays
    (1, 0), the right end (0, 2); every step costs nothing. Counts its calls."""

    obs_dim = 1
    num_actions = 2
    reward_dim = 2
    objective_names = ("left", "right")

    def __init__(self):
        self.position = 2
        self.resets = 0
        self.steps = 0

    def reset(self, seed=None, options=None):
        self.position = 2
        self.resets += 1
        return np.array([self.position / 4.0]), {"seed": seed}

    def step(self, action):
        self.steps += 1
        self.position += -1 if action == 0 else 1
        reward = np.zeros(2)
        terminated = self.position in (0, 4)
        if self.position == 0:
            reward[0] = 1.0
        if self.position == 4:
            reward[1] = 2.0
        return np.array([self.position / 4.0]), reward, terminated, False, {}


@pytest.fixture
def corridor():
    return Corridor()
