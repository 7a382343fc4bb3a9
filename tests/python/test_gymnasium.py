"""mofb.Env.from_gymnasium on duck-typed stand-ins of Gymnasium's spaces and wrappers (the
library does not need Gymnasium, and neither do these tests)."""
import sys
import traceback

import numpy as np
import pytest

import mofb
from conftest import SOURCE_DIR, small_agent

sys.path.insert(0, str(SOURCE_DIR / "examples" / "python"))
from gymnasium_env import Box, DeepSeaTreasure, Discrete, TimeLimit  # noqa: E402


class MultiDiscrete:
    def __init__(self, nvec):
        self.nvec = np.asarray(nvec)
        self.shape = self.nvec.shape


class Spec:
    def __init__(self, env_id, max_episode_steps=None):
        self.id, self.max_episode_steps = env_id, max_episode_steps


class Forgetful:
    """A wrapper that forwards reset/step but no attribute (reward_space stays unwrapped)."""

    def __init__(self, env):
        self.env = env
        self.observation_space, self.action_space = env.observation_space, env.action_space

    @property
    def unwrapped(self):
        return self.env

    def reset(self, seed=None, options=None):
        return self.env.reset(seed=seed)

    def step(self, action):
        return self.env.step(action)


class Recorder:
    """Records the actions it receives; a 2 x 2 Box observation; actions start at -1."""

    def __init__(self, observation_space=None, old_api=False):
        self.observation_space = observation_space or Box(-1, 1, (2, 2))
        self.action_space = Discrete(3, start=-1)
        self.reward_space = Box(0, 1, (2,))
        self.spec = Spec("recorder-v0", max_episode_steps=7)
        self.actions, self.old_api = [], old_api

    @property
    def unwrapped(self):
        return self

    def reset(self, seed=None, options=None):
        return np.zeros(self.observation_space.shape), {"seed": seed}

    def step(self, action):
        self.actions.append(action)
        obs = np.full(self.observation_space.shape, 0.5)
        if self.old_api:
            return obs, np.array([1.0, 0.0]), True, {}
        return obs, np.array([1.0, 0.0]), len(self.actions) >= 3, False, {}


def test_the_spec_is_read_from_the_spaces_the_time_limit_and_the_id():
    env = mofb.Env.from_gymnasium(TimeLimit(DeepSeaTreasure(), max_episode_steps=50))
    assert (env.obs_dim, env.num_actions, env.reward_dim, env.max_steps) == (2, 4, 2, 50)
    assert env.name == "DeepSeaTreasure"
    low, high = env.observation_bounds
    assert low.tolist() == [0, 0] and high.tolist() == [10, 10]
    assert env.reward_bounds[1].tolist() == pytest.approx([23.7, -1.0])
    recorder = mofb.Env.from_gymnasium(Recorder())
    assert (recorder.name, recorder.max_steps, recorder.obs_dim) == ("recorder-v0", 7, 4)
    assert recorder.observation_bounds[0].tolist() == [-1.0] * 4
    assert mofb.Env.from_gymnasium(Recorder(), max_steps=3, name="r").max_steps == 3


def test_actions_are_shifted_by_the_discrete_start_and_observations_flattened():
    inner = Recorder()
    env = mofb.Env.from_gymnasium(inner, clone=False)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (4,)
    env.step(0)
    env.step(2)
    assert inner.actions == [-1, 1]


def test_discrete_and_multi_discrete_observations_are_integer_boxes():
    discrete = mofb.Env.from_gymnasium(Recorder(observation_space=Discrete(5)))
    assert discrete.obs_dim == 1 and discrete.observation_bounds[1].tolist() == [4.0]
    multi = mofb.Env.from_gymnasium(Recorder(observation_space=MultiDiscrete([3, 4])))
    assert multi.obs_dim == 2 and multi.observation_bounds[1].tolist() == [2.0, 3.0]


def test_attributes_missing_on_a_wrapper_are_read_from_unwrapped():
    env = mofb.Env.from_gymnasium(Forgetful(DeepSeaTreasure()))
    assert env.reward_dim == 2


def test_the_old_four_tuple_step_ends_the_episode_on_done():
    env = mofb.Env.from_gymnasium(Recorder(old_api=True))
    env.reset(seed=0)
    assert env.step(0)[2] is True


def test_what_libmofb_cannot_use_is_refused_with_a_message():
    no_rewards = Recorder()
    del no_rewards.reward_space
    with pytest.raises(ValueError, match="reward_space"):
        mofb.Env.from_gymnasium(no_rewards)
    unusable = Recorder()
    unusable.action_space = object()  # neither Discrete nor a Box
    with pytest.raises(ValueError, match="Discrete or a Box"):
        mofb.Env.from_gymnasium(unusable)


def test_a_box_action_space_gives_continuous_actions_in_its_shape():
    continuous = Recorder()
    continuous.action_space = Box(-1, 1, (1,))
    env = mofb.Env.from_gymnasium(continuous)
    assert env.continuous_actions and env.action_dim == 1 and env.num_actions == 0
    env.reset(seed=0)
    env.step(np.array([0.5]))
    assert continuous.actions[-1].shape == (1,) and continuous.actions[-1][0] == 0.5
    with pytest.raises(mofb.RangeError):
        env.step(np.array([2.0]))


def test_results_equal_the_builtins_with_the_same_agent_and_seed():
    builtin = mofb.make("dst-convex")
    agent = small_agent(builtin, encoding="one_hot", steps=4000)
    python = mofb.Env.from_gymnasium(TimeLimit(DeepSeaTreasure(), max_episode_steps=100))
    options = dict(weights=21, utility="chebyshev", pool_episodes=32, gaussians=512)
    expected = mofb.extract(agent, builtin, **options)
    for threads in (1, 2):
        got = mofb.extract(agent, python, threads=threads, **options)
        assert got.archive_front.tolist() == expected.archive_front.tolist()
        assert got.selected_front.tolist() == expected.selected_front.tolist()
        assert np.array_equal(got.latents, expected.latents)


class Leaky(DeepSeaTreasure):
    def step(self, action):
        raise RuntimeError("the hull leaks")


def test_an_exception_in_step_reaches_the_caller_with_its_traceback():
    env = mofb.Env.from_gymnasium(Leaky())
    agent = mofb.Agent(mofb.make("dst-convex"), encoding="one_hot", z_dim=8, f_hidden=16,
                       b_hidden=16)
    with pytest.raises(RuntimeError, match="hull leaks") as caught:
        agent.train(env, 10)
    assert "step" in [f.name for f in traceback.extract_tb(caught.value.__traceback__)]


def _batch_and_rows(make, actions):
    """step_batch over copies, and step() copy by copy on equal copies: both results."""
    from mofb.env import _PythonEnvAdapter, _GymnasiumAdapter

    def adapters():
        made = []
        for _ in actions:
            inner = make()
            if hasattr(inner, "observation_space"):
                inner = _GymnasiumAdapter(inner)
            made.append(_PythonEnvAdapter(inner, 4 if hasattr(inner, "env") else 2, 2))
        return made

    batch = adapters()
    obs, rewards, terminated, truncated = batch[0].step_batch(batch, np.array(actions))
    rows = [a.step(action) for a, action in zip(adapters(), actions)]
    return (obs, rewards, terminated, truncated), rows


@pytest.mark.parametrize("old_api", [False, True])
def test_a_batch_of_copies_converts_like_each_step(old_api):
    (obs, rewards, terminated, truncated), rows = _batch_and_rows(
        lambda: Recorder(old_api=old_api), [0, 1, 2])
    assert obs.tolist() == np.concatenate([r[0] for r in rows]).tolist()  # 2 x 2, flattened
    assert rewards.tolist() == np.concatenate([r[1] for r in rows]).tolist()
    assert terminated.tolist() == [float(r[2]) for r in rows]
    assert truncated.tolist() == [float(r[3]) for r in rows]


class Plain:
    """A from_python object whose step returns what it is told to."""

    def __init__(self, result):
        self.result = result

    def reset(self, seed=None):
        return np.zeros(2)

    def step(self, action):
        return self.result(action)


def test_unusual_rows_in_a_batch_are_checked_one_by_one():
    from collections import namedtuple
    Step = namedtuple("Step", "obs reward terminated truncated")
    # A tuple subclass is accepted by step(), so by the batch too.
    (obs, _, terminated, _), _ = _batch_and_rows(
        lambda: Plain(lambda a: Step((a, 0), (1.0, 2.0), a == 1, False)), [0, 1])
    assert obs.tolist() == [0, 0, 1, 0] and terminated.tolist() == [0.0, 1.0]
    # One bad row fails the batch with the message step() gives for it.
    def bad_second(action):
        return (np.zeros(2), np.zeros(3 if action == 1 else 2), False, False)
    with pytest.raises(ValueError, match=r"step\(\)'s reward has shape \(3,\), expected \(2,\)"):
        _batch_and_rows(lambda: Plain(bad_second), [0, 1])
    with pytest.raises(TypeError, match="real numbers"):
        _batch_and_rows(lambda: Plain(lambda a: (np.array(["a", "b"]), np.zeros(2), 0, 0)),
                        [0, 1])
