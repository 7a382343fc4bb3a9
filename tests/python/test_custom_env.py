"""Environments written in Python: their errors reach the caller, and they pretrain and extract."""
import traceback

import numpy as np
import pytest

import mofb
from conftest import Corridor, small_agent


class FailingCorridor(Corridor):
    """Raises from step() on its `fail_at`-th call."""

    def __init__(self, fail_at):
        super().__init__()
        self.fail_at = fail_at

    def step(self, action):
        if self.steps + 1 == self.fail_at:
            self.steps += 1
            raise KeyError("the corridor flooded")
        return super().step(action)


def test_exception_in_step_reaches_the_caller_with_its_traceback():
    env = mofb.Env.from_python(FailingCorridor(fail_at=2))
    env.reset()
    env.step(1)
    with pytest.raises(KeyError, match="flooded") as caught:
        env.step(1)
    frames = [f.name for f in traceback.extract_tb(caught.value.__traceback__)]
    assert "step" in frames  # the user's own frame is in the traceback
    assert any("libmofb: mofb_env_step: callback 'step'" in n for n in caught.value.__notes__)


def test_exception_during_training_stops_it_and_propagates():
    env = mofb.Env.from_python(FailingCorridor(fail_at=50))
    agent = mofb.Agent(env, encoding="raw", z_dim=8, f_hidden=16, b_hidden=16)
    with pytest.raises(KeyError, match="flooded"):
        agent.train(env, 1000)
    assert agent.info["env_steps"] < 50


def test_exception_in_reset_propagates():
    class BadReset(Corridor):
        def reset(self, seed=None, options=None):
            raise RuntimeError(f"no reset for seed {seed}")

    env = mofb.Env.from_python(BadReset())
    with pytest.raises(RuntimeError, match="no reset for seed 9"):
        env.reset(seed=9)


@pytest.mark.parametrize("bad_obs, error", [
    (np.zeros(3), ValueError),         # wrong length
    ("abc", TypeError),                # not numbers
    (np.array([1 + 2j]), TypeError),   # complex
])
def test_bad_observations_raise_value_or_type_errors(bad_obs, error):
    class Bad(Corridor):
        def step(self, action):
            return bad_obs, np.zeros(2), False, False, {}

    env = mofb.Env.from_python(Bad())
    env.reset()
    with pytest.raises(error):
        env.step(0)
    # The same through an extraction's chunks of copies (the batched callbacks).
    assert env.has_clone
    agent = mofb.Agent(env, encoding="raw", z_dim=8, f_hidden=16, b_hidden=16)
    with pytest.raises(error):
        mofb.extract(agent, env, weights=3, pool_episodes=4, gaussians=64, allow_untrained=True)


def test_non_finite_reward_is_rejected_by_the_library():
    class NanReward(Corridor):
        def step(self, action):
            return np.zeros(1), np.array([np.nan, 0.0]), False, False, {}

    env = mofb.Env.from_python(NanReward())
    env.reset()
    with pytest.raises(mofb.CallbackError, match="NaN|non-finite|infinite"):
        env.step(0)


def test_wrong_step_tuple_is_a_type_error():
    class Short(Corridor):
        def step(self, action):
            return np.zeros(1), np.zeros(2)

    env = mofb.Env.from_python(Short())
    env.reset()
    with pytest.raises(TypeError, match="step\\(\\) must return"):
        env.step(0)


def test_library_enforces_the_step_limit_on_python_envs():
    class Endless(Corridor):
        def step(self, action):
            return np.zeros(1), np.zeros(2), False, False, {}

    env = mofb.Env.from_python(Endless(), max_steps=3)
    env.reset()
    assert [env.step(0)[3] for _ in range(3)] == [False, False, True]
    with pytest.raises(mofb.StateError):
        env.step(0)


def test_python_env_is_pretrained_and_extracted():
    corridor = Corridor()
    env = mofb.Env.from_python(corridor, max_steps=12)
    agent = small_agent(env, encoding="raw", steps=2500)
    assert corridor.steps == 2500
    result = mofb.extract(agent, env, weights=11, utility="chebyshev", pool_episodes=16,
                          gaussians=256)
    points = {tuple(p) for p in result.selected_front}
    # Both ends of the corridor are Pareto-optimal: (1, 0) and (0, 2).
    assert points == {(1.0, 0.0), (0.0, 2.0)}
    assert result.reference_front is None and not result.metrics["selected"]["has_reference"]


def test_exception_inside_an_extraction_propagates():
    env = mofb.Env.from_python(FailingCorridor(fail_at=10**9))
    agent = small_agent(env, encoding="raw", steps=600)
    env.unwrapped.fail_at = env.unwrapped.steps + 20
    with pytest.raises(KeyError, match="flooded"):
        mofb.extract(agent, env, weights=5, pool_episodes=8, gaussians=16)


def test_exception_on_a_library_thread_goes_to_the_unraisable_hook(monkeypatch):
    """mofb_job_start runs the job on a thread libmofb owns: no Python caller waits there, so a
    Python environment's exception is reported through sys.unraisablehook and the job fails
    with the library's CallbackError (the mofb package's Job.start uses a Python thread and
    re-raises instead)."""
    import sys
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", lambda u: seen.append(u.exc_value))
    env = mofb.Env.from_python(FailingCorridor(fail_at=10**9))
    agent = small_agent(env, encoding="raw", steps=600)
    env.unwrapped.fail_at = env.unwrapped.steps + 5
    job = mofb.capi.mofb_job_create(agent._handle, env._handle, None)
    mofb.capi.mofb_job_start(job)
    with pytest.raises(mofb.CallbackError, match="callback 'step'"):
        mofb.capi.mofb_job_wait(job)
    assert len(seen) == 1 and isinstance(seen[0], KeyError)


class Box:
    """A duck-typed stand-in for gymnasium.spaces.Box: low, high and shape."""

    def __init__(self, low, high, shape):
        self.low = np.broadcast_to(np.asarray(low, dtype=np.float32), shape)
        self.high = np.broadcast_to(np.asarray(high, dtype=np.float32), shape)
        self.shape = shape


class CellCorridor(Corridor):
    """The corridor with integer cells 0..4 as observations, and Box spaces that say so."""

    observation_space = Box(0, 4, (1,))
    reward_space = Box(0, 2, (2,))

    def reset(self, seed=None, options=None):
        obs, info = super().reset(seed=seed)
        return obs * 4.0, info

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs * 4.0, reward, terminated, truncated, info


def test_box_bounds_are_declared_and_give_a_one_hot_agent():
    env = mofb.Env.from_python(CellCorridor(), max_steps=12)
    low, high = env.observation_bounds
    assert low.tolist() == [0.0] and high.tolist() == [4.0]
    assert env.reward_bounds[1].tolist() == [2.0, 2.0]
    agent = small_agent(env, encoding="one_hot", steps=1500)
    result = mofb.extract(agent, env, weights=11, utility="chebyshev", pool_episodes=16,
                          gaussians=256)
    assert {tuple(p) for p in result.archive_front} == {(1.0, 0.0), (0.0, 2.0)}


def test_explicit_bounds_override_the_spaces_and_false_declares_none():
    env = mofb.Env.from_python(CellCorridor(), obs_bounds=(-1, 9), reward_bounds=False)
    assert env.observation_bounds[1].tolist() == [9.0]
    assert np.isinf(env.reward_bounds[0]).all()
    unbounded = mofb.Env.from_python(CellCorridor(), obs_bounds=False)
    assert np.isinf(unbounded.observation_bounds[0]).all()
    with pytest.raises(mofb.InvalidArgumentError, match="obs_low"):
        mofb.Env.from_python(CellCorridor(), obs_bounds=(3, 1))
    with pytest.raises(TypeError, match="obs_bounds"):
        mofb.Env.from_python(CellCorridor(), obs_bounds=3)


def test_an_observation_outside_the_declared_bounds_is_a_callback_error():
    env = mofb.Env.from_python(CellCorridor(), obs_bounds=(0, 3))
    env.reset(seed=0)
    env.step(1)  # cell 3
    with pytest.raises(mofb.CallbackError, match=r"observation\[0\] = 4, outside its declared"):
        env.step(1)  # cell 4
    untrained = mofb.Agent(mofb.Env.from_python(CellCorridor()), encoding="one_hot")
    with pytest.raises(mofb.InvalidArgumentError):
        # The one-hot layout 0..4 does not cover an environment declared unbounded.
        untrained.train(mofb.Env.from_python(CellCorridor(), obs_bounds=False), 10)


class Unclonable(Corridor):
    """Holds something copy.deepcopy refuses (a generator), as a simulator connection would."""

    def __init__(self):
        super().__init__()
        self.connection = (i for i in range(3))


def _front_and_selection(env, agent, threads):
    result = mofb.extract(agent, env, weights=11, utility="chebyshev", pool_episodes=16,
                          gaussians=256, threads=threads)
    return result.archive_front.tolist(), result.selected_front.tolist()


def test_a_deep_copyable_env_is_cloned_and_extracts_as_in_place():
    corridor = Corridor()
    cloned = mofb.Env.from_python(corridor, max_steps=12)
    in_place = mofb.Env.from_python(Corridor(), max_steps=12, clone=False)
    copy = cloned.clone()
    copy.reset(seed=0)
    copy.step(1)
    assert corridor.steps == 0  # the copy stepped its own object
    with pytest.raises(mofb.NotSupportedError):
        in_place.clone()
    assert not mofb.Env.from_python(Unclonable()).has_clone
    agent = small_agent(in_place, encoding="raw", steps=1500)
    expected = _front_and_selection(in_place, agent, threads=1)
    assert _front_and_selection(cloned, agent, threads=1) == expected
    assert _front_and_selection(cloned, agent, threads=2) == expected


@pytest.mark.parametrize("threads", [1, 2])
def test_an_exception_in_a_copy_reaches_the_caller_with_its_traceback(threads):
    env = mofb.Env.from_python(FailingCorridor(fail_at=10**9))
    agent = small_agent(env, encoding="raw", steps=600)
    env.unwrapped.fail_at = env.unwrapped.steps + 20  # the copies carry it
    with pytest.raises(KeyError, match="flooded") as caught:
        mofb.extract(agent, env, weights=5, pool_episodes=8, gaussians=64, threads=threads)
    frames = [frame.name for frame in traceback.extract_tb(caught.value.__traceback__)]
    assert "step" in frames
    # The environment is usable again: no exception is left over for the next call.
    env.unwrapped.fail_at = 10**9
    mofb.extract(agent, env, weights=5, pool_episodes=8, gaussians=64, threads=threads)
