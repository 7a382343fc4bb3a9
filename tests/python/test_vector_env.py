"""mofb.VectorEnv: a numpy-vectorised Python environment whose lanes are the Env's copies."""
import gc
import sys
import traceback

import numpy as np
import pytest

import mofb
from conftest import SOURCE_DIR, small_agent

sys.path.insert(0, str(SOURCE_DIR / "examples" / "python"))
from vector_grid import VectorDeepSeaTreasure  # noqa: E402


class Counting(VectorDeepSeaTreasure):
    """Counts its calls and the lanes each step call covered."""

    def __init__(self, num_envs):
        super().__init__(num_envs)
        self.step_calls, self.widest = 0, 0

    def step(self, actions, lanes):
        self.step_calls += 1
        self.widest = max(self.widest, len(lanes))
        return super().step(actions, lanes)


class Flooding(VectorDeepSeaTreasure):
    def step(self, actions, lanes):
        raise KeyError("the hold flooded")


def test_lanes_are_the_copies_and_are_given_back():
    vector = Counting(4)
    env = mofb.VectorEnv.from_python(vector, 4, obs_bounds=([0, 0], [10, 10]))
    assert (env.name, env.obs_dim, env.num_actions, env.reward_dim, env.max_steps) == (
        "vector-dst", 2, 4, 2, 100)
    env.reset(seed=0)
    obs, reward, terminated, _, _ = env.step(1)  # down: the first treasure
    assert obs.tolist() == [1.0, 0.0] and reward.tolist() == [0.7, -1.0] and terminated
    copies = [env.clone() for _ in range(3)]  # lanes 1..3
    with pytest.raises(RuntimeError, match="lanes is in use"):
        env.clone()
    del copies
    gc.collect()
    env.clone()  # a lane came back


def test_results_equal_the_builtins_and_chunks_are_one_call_per_step():
    builtin = mofb.make("dst-convex")
    agent = small_agent(builtin, encoding="one_hot", steps=4000)
    options = dict(weights=21, utility="chebyshev", pool_episodes=32, gaussians=512)
    expected = mofb.extract(agent, builtin, **options)
    for threads in (1, 2):
        vector = Counting(600)
        env = mofb.VectorEnv.from_python(vector, 600, obs_bounds=([0, 0], [10, 10]))
        got = mofb.extract(agent, env, threads=threads, **options)
        assert got.archive_front.tolist() == expected.archive_front.tolist()
        assert got.selected_front.tolist() == expected.selected_front.tolist()
        assert np.array_equal(got.latents, expected.latents)
        assert vector.widest >= 32  # whole chunks in one call
        assert vector.step_calls * 8 < got.info["env_steps"]


@pytest.mark.parametrize("threads", [1, 2])
def test_an_exception_in_the_vector_step_reaches_the_caller(threads):
    env = mofb.VectorEnv.from_python(Flooding(600), 600, obs_bounds=([0, 0], [10, 10]))
    agent = mofb.Agent(env, encoding="one_hot", z_dim=8, f_hidden=16, b_hidden=16)
    with pytest.raises(KeyError, match="flooded") as caught:
        mofb.extract(agent, env, weights=5, pool_episodes=8, gaussians=64, threads=threads,
                     allow_untrained=True)
    assert "step" in [f.name for f in traceback.extract_tb(caught.value.__traceback__)]


def test_too_few_lanes_for_a_chunk_is_a_clear_error():
    env = mofb.VectorEnv.from_python(VectorDeepSeaTreasure(8), 8, obs_bounds=([0, 0], [10, 10]))
    agent = mofb.Agent(env, encoding="one_hot", z_dim=8, f_hidden=16, b_hidden=16)
    with pytest.raises(RuntimeError, match="num_envs"):
        mofb.extract(agent, env, weights=5, pool_episodes=8, gaussians=64, allow_untrained=True)


def test_bad_arguments_are_refused_naming_them():
    with pytest.raises(TypeError, match="step"):
        mofb.VectorEnv.from_python(object(), 4, obs_dim=2, num_actions=4, reward_dim=2)
    with pytest.raises(ValueError, match="num_envs"):
        mofb.VectorEnv.from_python(VectorDeepSeaTreasure(4), 0)


def _outputs(agent):
    cells = np.array([[r, c] for r in range(11) for c in range(11)], dtype=float)
    z = agent.embed(cells)
    return z, agent.q_values(cells, z)


def test_training_steps_the_lanes_together_and_equals_the_builtins():
    params = {"batch_size": 32, "random_steps": 500, "collection_envs": 8}
    options = dict(encoding="one_hot", z_dim=16, f_hidden=32, b_hidden=32, seed=2,
                   params=params)
    builtin = mofb.make("dst-convex")
    expected = mofb.Agent(builtin, **options)
    expected.train(builtin, 2000)
    vector = Counting(8)
    env = mofb.VectorEnv.from_python(vector, 8, obs_bounds=([0, 0], [10, 10]))
    agent = mofb.Agent(env, **options)
    agent.train(env, 1200)
    agent.train(env, 800)  # whole rounds: the lanes' episodes resume
    assert vector.widest == 8 and vector.step_calls == 2000 // 8
    for got, want in zip(_outputs(agent), _outputs(expected)):
        assert np.array_equal(got, want)
    # The agent keeps 7 lanes for its collection; with one lane again they come back.
    with pytest.raises(RuntimeError, match="lanes is in use"):
        env.clone()
    agent.set_param("collection_envs", 1)
    gc.collect()
    copies = [env.clone() for _ in range(7)]
    assert len(copies) == 7


def test_an_exception_in_a_training_lane_reaches_the_caller():
    env = mofb.VectorEnv.from_python(Flooding(4), 4, obs_bounds=([0, 0], [10, 10]))
    agent = mofb.Agent(env, encoding="one_hot", z_dim=8, f_hidden=16, b_hidden=16,
                       params={"collection_envs": 4})
    with pytest.raises(KeyError, match="flooded") as caught:
        agent.train(env, 100)
    assert "step" in [f.name for f in traceback.extract_tb(caught.value.__traceback__)]
    assert agent.info["env_steps"] == 0
