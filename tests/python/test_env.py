"""Built-in environments through the Python package: episodes, fronts, errors."""
import gc
import json
import weakref

import numpy as np
import pytest

import mofb
from conftest import REFDATA, Corridor


def test_builtin_ids_and_aliases():
    assert mofb.builtin_ids() == ["dst-convex", "dst-concave", "dst-mirrored", "ftn-5", "ftn-6", "ftn-7",
                                  "four-room", "resource-gathering", "mo-mountaincar",
                                  "minecart-deterministic", "mo-mountaincarcontinuous"]
    assert mofb.make("deep-sea-treasure-v0").name == "dst-convex"
    assert mofb.make("fruit-tree-v0").reward_dim == 6
    assert mofb.make("four-room-v0").name == "four-room"
    assert mofb.make("resource-gathering-v0").name == "resource-gathering"
    assert mofb.make("mo-mountaincar-v0").name == "mo-mountaincar"
    assert mofb.make("minecart-deterministic-v0").name == "minecart-deterministic"


def test_four_room_episode_and_exact_front():
    env = mofb.make("four-room")
    obs, info = env.reset()
    np.testing.assert_array_equal(obs, [12, 0] + [0] * 12)
    # LEFT into the border, then RIGHT: positions follow MO-Gymnasium's action order.
    obs, reward, terminated, truncated, info = env.step(0)
    np.testing.assert_array_equal(obs[:2], [12, 0])
    obs, reward, terminated, truncated, info = env.step(2)
    np.testing.assert_array_equal(obs[:2], [12, 1])
    np.testing.assert_array_equal(env.pareto_front(), [[5, 5, 5]])
    assert len(env.pareto_front(gamma=0.99)) > 10


def test_procedural_mazes():
    env = mofb.make("maze-16x16-k3-s7")
    assert (env.obs_dim, env.num_actions, env.reward_dim, env.max_steps) == (2, 4, 3, 64)
    assert env.objective_names == ("treasure_1", "treasure_2", "time")
    front = env.pareto_front()
    assert 1 <= len(front) <= 10
    np.testing.assert_array_equal(front, mofb.make("maze-16x16-k3-s7").pareto_front())
    with pytest.raises(mofb.RangeError, match="k \\(objectives\\) must be in"):
        mofb.make("maze-16x16-k9-s7")
    with pytest.raises(mofb.Error, match="seed 0 cannot produce"):
        mofb.make("maze-3x3-k2-n8-s0")


def test_spec_and_repr():
    env = mofb.make("dst-concave")
    assert (env.obs_dim, env.num_actions, env.reward_dim, env.max_steps) == (2, 4, 2, 100)
    assert env.objective_names == ("treasure", "time")
    low, high = env.observation_bounds
    np.testing.assert_array_equal(low, [0, 0])
    np.testing.assert_array_equal(high, [10, 10])
    assert "dst-concave" in repr(env) and "treasure" in repr(env)


def test_reset_and_step_follow_gymnasium():
    env = mofb.make("dst-convex")
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.float64 and obs.tolist() == [0.0, 0.0] and info == {}
    obs, reward, terminated, truncated, info = env.step(1)  # down: the first treasure
    assert obs.tolist() == [1.0, 0.0]
    assert reward.tolist() == [0.7, -1.0]
    assert terminated is True and truncated is False
    assert env.episode_steps == 1
    with pytest.raises(mofb.StateError, match="reset"):
        env.step(1)


def test_scaled_observations_and_step_limit():
    env = mofb.make("dst-convex", obs_mode="scaled", max_steps=3)
    env.reset()
    obs, *_ = env.step(3)  # right
    np.testing.assert_allclose(obs, [0.0, 0.1])
    env.step(2)
    *_, truncated, _ = env.step(3)
    assert truncated


@pytest.mark.parametrize("variant, env_id", [("deep-sea-treasure-v0", "dst-convex"),
                                             ("deep-sea-treasure-concave-v0", "dst-concave"),
                                             ("deep-sea-treasure-mirrored-v0", "dst-mirrored")])
def test_pareto_front_matches_the_reference_data(variant, env_id):
    with open(REFDATA / "dst.json") as f:
        reference = json.load(f)["variants"][variant]
    env = mofb.make(env_id)
    np.testing.assert_allclose(env.pareto_front(), reference["pareto_front_gamma_1"], rtol=1e-6)
    np.testing.assert_allclose(env.pareto_front(gamma=0.99),
                               reference["pareto_front_gamma_0.99_derived"], rtol=1e-6)
    hv = mofb.pareto.hypervolume(env.pareto_front(), [0, -25])
    assert hv == pytest.approx(reference["hypervolume_gamma_1_ref_0_-25_derived"], rel=1e-9)


def test_pareto_front_of_an_objective_subset():
    env = mofb.make("ftn-6")
    full = env.pareto_front()
    assert full.shape == (64, 6)
    pair = env.pareto_front(objectives=[2, 3])
    assert pair.shape[1] == 2 and 1 <= len(pair) < 64
    with pytest.raises(mofb.RangeError):
        env.pareto_front(objectives=[9])


def test_errors_are_typed_exceptions_with_the_library_message():
    with pytest.raises(mofb.NotFoundError, match="unknown environment id 'nope'") as caught:
        mofb.make("nope")
    assert isinstance(caught.value, LookupError) and caught.value.status == -11
    with pytest.raises(ValueError, match="obs_mode"):
        mofb.make("dst-convex", obs_mode="pixels")
    with pytest.raises(TypeError):
        mofb.make(42)
    env = mofb.make("dst-convex")
    env.reset()
    with pytest.raises(ValueError, match="action is 7"):
        env.step(7)
    with pytest.raises(TypeError, match="action must be an int"):
        env.step(1.5)
    with pytest.raises(mofb.NotSupportedError):
        mofb.Env.from_python(Corridor()).pareto_front()


def test_low_level_length_mismatch_raises_range_error():
    env = mofb.make("dst-convex")
    with pytest.raises(mofb.RangeError, match="obs_len is 3, expected 2"):
        mofb.capi.mofb_env_reset(3, env._handle, 0)


def test_clone_is_independent_and_close_is_safe():
    env = mofb.make("dst-convex")
    env.reset()
    env.step(3)
    copy = env.clone()
    obs, _ = copy.reset()
    assert obs.tolist() == [0.0, 0.0] and env.episode_steps == 1
    with env:
        pass
    assert env.closed
    with pytest.raises(mofb.StateError, match="closed"):
        env.reset()
    env.close()  # idempotent


def test_python_env_steps_through_the_library(corridor):
    env = mofb.Env.from_python(corridor, max_steps=10)
    assert (env.obs_dim, env.num_actions, env.reward_dim) == (1, 2, 2)
    assert env.objective_names == ("left", "right") and env.name == "Corridor"
    env.reset(seed=5)
    env.step(1)
    obs, reward, terminated, truncated, _ = env.step(1)
    assert obs.tolist() == [1.0] and reward.tolist() == [0.0, 2.0] and terminated
    assert corridor.resets == 1 and corridor.steps == 2
    assert np.isinf(env.observation_bounds[1][0])


def test_python_env_is_released_with_its_handle():
    obj = Corridor()
    ref = weakref.ref(obj)
    env = mofb.Env.from_python(obj)
    env.reset()
    del obj
    assert ref() is not None  # the environment holds it
    env.close()
    del env
    gc.collect()
    assert ref() is None


def test_gymnasium_style_spaces_are_read():
    class Space:
        def __init__(self, shape=None, n=None):
            self.shape, self.n = shape, n

    class Spaced:
        observation_space = Space(shape=(1,))
        action_space = Space(n=2)
        reward_space = Space(shape=(2,))
        reset, step = Corridor.reset, Corridor.step

        def __init__(self):
            self.position, self.resets, self.steps = 2, 0, 0

    env = mofb.Env.from_python(Spaced())
    assert (env.obs_dim, env.num_actions, env.reward_dim) == (1, 2, 2)
    assert env.objective_names == ("objective_0", "objective_1")
    env.reset()
    assert env.step(0)[0].tolist() == [0.25]
    with pytest.raises(ValueError, match="obs_dim is not given"):
        mofb.Env.from_python(object())


def test_continuous_actions_of_the_mountain_car():
    env = mofb.make("mo-mountaincarcontinuous-v0")
    assert env.continuous_actions and env.action_dim == 1 and env.num_actions == 0
    assert env.objective_names == ("time", "fuel") and env.max_steps == 999
    low, high = env.action_bounds
    assert low.tolist() == [-1.0] and high.tolist() == [1.0]
    assert "action_dim=1" in repr(env)
    obs, _ = env.reset(seed=3)
    assert obs.shape == (2,) and -0.6 <= obs[0] < -0.4
    obs2, reward, terminated, truncated, _ = env.step(np.array([0.5]))
    assert reward.tolist() == [-1.0, -0.25] and not terminated and not truncated
    _, reward, _, _, _ = env.step(-1.0)  # a scalar for a one-dimensional action
    assert reward[1] == -1.0
    with pytest.raises(mofb.RangeError, match=r"action\[0\] = 1.5 is outside \[-1, 1\]"):
        env.step([1.5])
    with pytest.raises(mofb.InvalidArgumentError, match="not a finite number"):
        env.step([float("nan")])
    with pytest.raises(ValueError, match="action"):
        env.step([0.1, 0.2])
    assert env.episode_steps == 2  # the refused steps changed nothing
    with pytest.raises(mofb.InvalidArgumentError, match="discrete actions"):
        mofb.make("dst-convex").action_bounds
    # An agent for it is a continuous one (tests/python/test_continuous_agent.py).
    assert mofb.Agent(env, z_dim=4, f_hidden=8, b_hidden=8, actor_hidden=8).kind == "continuous"


def test_env_is_not_constructed_from_an_id():
    # The door is mofb.make: the constructor says so instead of a SWIG TypeError.
    with pytest.raises(TypeError, match=r"call mofb.make\('dst-convex'\)"):
        mofb.Env("dst-convex")
    with pytest.raises(TypeError, match="from_python"):
        mofb.Env(42)
