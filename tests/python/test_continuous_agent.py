"""Agents with continuous actions from Python: training, the actor's actions, Q-values of given
actions, B of outcomes, reward latents, checkpoints and extraction; the MuJoCo environments by
id when the plugin is built (MOFB_PLUGIN_PATH)."""
import os

import numpy as np
import pytest

import mofb


def small_agent(env, seed=0):
    return mofb.Agent(env, z_dim=8, f_hidden=32, b_hidden=32, actor_hidden=32, seed=seed,
                      params={"batch_size": 32, "random_steps": 100})


def test_train_act_and_query():
    env = mofb.make("mo-mountaincarcontinuous")
    agent = small_agent(env)
    assert agent.kind == "continuous"
    info = agent.train(env, 300)
    assert info["updates"] > 0 and info["action_dim"] == 1 and info["num_actions"] == 0
    z = np.zeros(8)
    z[0] = np.sqrt(8)
    action = agent.act([-0.5, 0.0], z)
    assert action.shape == (1,) and -1 <= action[0] <= 1
    actions = agent.act(np.array([[-0.5, 0.0], [0.3, 0.05]]), z)
    assert actions.shape == (2, 1)
    q = agent.q_values([-0.5, 0.0], z, action)
    assert np.isfinite(q)
    assert agent.q_values([-0.5, 0.0], z, -action) != q
    embedded = agent.embed_outcomes([-0.5, 0.0], [0.5])
    assert embedded.shape == (8,) and abs(np.linalg.norm(embedded) - np.sqrt(8)) < 1e-5  # float32 networks
    latent = agent.reward_latent([0.0, 1.0])
    assert latent.shape == (8,)
    with pytest.raises(TypeError, match="needs the actions"):
        agent.q_values([-0.5, 0.0], z)
    with pytest.raises(mofb.RangeError, match=r"actions\[0\]"):
        agent.q_values([-0.5, 0.0], z, [2.0])
    with pytest.raises(mofb.InvalidArgumentError, match="mofb_agent_embed_outcomes"):
        agent.embed([-0.5, 0.0])
    with pytest.raises(mofb.NotFoundError):
        agent.get_param("epsilon")  # a discrete agent's
    assert "policy_noise" in agent.params
    assert [p["name"] for p in mofb.agent.param_info("continuous")] == list(agent.params)


def test_checkpoint_round_trip(tmp_path):
    env = mofb.make("mo-mountaincarcontinuous")
    agent = small_agent(env, seed=3)
    agent.train(env, 200)
    path = tmp_path / "car.mofb"
    agent.save(path)
    loaded = mofb.Agent.load(path)
    assert loaded.kind == "continuous" and loaded.info["updates"] == agent.info["updates"]
    z = np.full(8, 1.0)
    assert np.array_equal(agent.act([-0.4, 0.0], z), loaded.act([-0.4, 0.0], z))


def test_extraction_selects_per_weight():
    env = mofb.make("mo-mountaincarcontinuous")
    agent = small_agent(env, seed=4)
    agent.train(env, 300)
    result = mofb.extract(agent, env, weights=[[1, 0], [0.5, 0.5], [0, 1]], pool_size=8,
                          pool_episodes=2, gaussians=8, horizon=60, seed=1)
    assert len(result.weights) == 3
    assert result.info["num_candidates"] == 16
    with pytest.raises(mofb.NotSupportedError, match="waypoint"):
        mofb.extract(agent, env, weights=[[1, 0]], waypoint_hop=3, horizon=10)


def test_the_explorer_page_of_a_continuous_job(tmp_path):
    import json
    import re
    env = mofb.make("mo-mountaincarcontinuous")
    agent = small_agent(env, seed=5)
    agent.train(env, 300)
    job = mofb.Job(agent, env, pool_size=8, pool_episodes=2, gaussians=8, horizon=60, seed=1)
    job.set_weights([[1, 0], [0.5, 0.5], [0, 1]])
    job.run()
    job.to_html(tmp_path / "car.html")
    text = (tmp_path / "car.html").read_text()
    data = json.loads(re.search(r'id="mofb-data">(.*?)</script>', text, re.S).group(1))
    assert data["agent"]["kind"] == "continuous"
    assert data["layout"] is None  # no map: the page draws returns over time
    selected = {s["candidate"] for s in data["results"]["selections"]}
    for candidate in selected:
        trace = data["traces"][str(candidate)]
        assert 1 <= trace["steps"] <= 60 and trace["positions"] == []
        assert len(trace["returns"][0]) == 2


@pytest.mark.skipif(not os.environ.get("MOFB_PLUGIN_PATH"),
                    reason="the MuJoCo plugin is not built (MOFB_PLUGIN_PATH unset)")
def test_mujoco_environments_by_id():
    assert {"mo-hopper-2d-v4", "mo-halfcheetah-v4"} <= set(mofb.registered_ids())
    env = mofb.make("mo-hopper-2d-v4")
    assert env.action_dim == 3 and env.feature_dim == 1 and env.obs_dim == 11
    env.reset(seed=0)
    _, reward, _, _, _ = env.step(np.zeros(3))
    assert reward.shape == (2,)
    velocity = env.outcome_features()
    assert velocity.shape == (1,) and np.isfinite(velocity[0])
    with pytest.raises(mofb.InvalidArgumentError, match="MOFB_OBS_RAW"):
        mofb.make("mo-halfcheetah-v4", obs_mode="scaled")


class Slider:
    """A Python environment with continuous actions: a point on [-1, 1] pushed by a force in
    [-0.5, 0.5]; the objectives are its speed to the right (an outcome feature, not in the
    observation) and the force's cost. Episodes last 20 steps."""

    obs_dim = 1
    reward_dim = 2
    max_steps = 20
    objective_names = ("right", "effort")
    feature_names = ("velocity",)

    def __init__(self):
        self.x = 0.0
        self.velocity = 0.0
        self.action_space = type("Box", (), {"low": np.array([-0.5]), "high": np.array([0.5]),
                                             "shape": (1,)})()

    def reset(self, seed=None):
        self.x = 0.0
        return np.array([self.x])

    def step(self, action):
        assert isinstance(action, np.ndarray) and action.shape == (1,)
        before = self.x
        self.x = float(np.clip(self.x + action[0], -1.0, 1.0))
        self.velocity = self.x - before
        return np.array([self.x]), np.array([self.velocity, -action[0] ** 2]), False, False

    def outcome_features(self):
        return np.array([self.velocity])


def test_a_python_environment_with_continuous_actions_and_outcome_features():
    env = mofb.Env.from_python(Slider())
    assert env.continuous_actions and env.num_actions == 0 and env.action_dim == 1
    assert env.feature_dim == 1
    np.testing.assert_array_equal(env.action_bounds[0], [-0.5])
    env.reset(seed=0)
    env.step(np.array([0.25]))
    np.testing.assert_allclose(env.outcome_features(), [0.25])
    with pytest.raises(mofb.RangeError, match="action"):
        env.step(np.array([0.9]))  # outside the declared box: refused before the object sees it
    agent = small_agent(env, seed=6)
    agent.train(env, 300)
    result = mofb.extract(agent, env, weights=[[1, 0], [0, 1]], pool_size=8, pool_episodes=2,
                          gaussians=8, seed=2)
    assert len(result.weights) == 2


def test_a_python_environment_declaring_features_needs_outcome_features():
    class NoFeatures(Slider):
        outcome_features = None
    with pytest.raises(TypeError, match="outcome_features"):
        mofb.Env.from_python(NoFeatures())
    with pytest.raises(TypeError, match="not both"):
        mofb.Env.from_python(Slider(), num_actions=2, action_bounds=([-1], [1]))
