"""Agents from Python: training, queries, checkpoints (also the CLI's), argument errors."""
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import mofb
from conftest import small_agent


def test_training_reports_progress_and_can_be_stopped():
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=8, f_hidden=16, b_hidden=16)
    seen = []
    summary = agent.train(env, 600, report_every=200, progress=lambda p: seen.append(p["done"]))
    assert seen == [200, 400, 600] and summary["env_steps"] == 600 and not summary["stopped"]
    summary = agent.train(env, 600, report_every=100, progress=lambda p: p["done"] >= 200)
    assert summary["stopped"] and summary["env_steps"] == 800


def test_exception_in_progress_propagates_with_a_note():
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=8, f_hidden=16, b_hidden=16)

    def progress(p):
        raise ZeroDivisionError("progress failed")

    with pytest.raises(ZeroDivisionError, match="progress failed") as caught:
        agent.train(env, 300, report_every=100, progress=progress)
    assert "stopped by the progress callback" in caught.value.__notes__[0]


def test_training_releases_the_gil():
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=32, f_hidden=64, b_hidden=64, params={"random_steps": 200})
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.002)

    thread = threading.Thread(target=tick)
    thread.start()
    start = time.perf_counter()
    agent.train(env, 2000)
    elapsed = time.perf_counter() - start
    done.set()
    thread.join()
    # With the GIL held, the ticker would not run at all during training.
    assert elapsed > 0.1
    assert len(ticks) >= max(5, int(elapsed / 0.002 * 0.2))


def test_queries_single_and_batched(dst_agent):
    z = dst_agent.embed([0.1, 0.0])
    assert z.shape == (16,) and np.linalg.norm(z) == pytest.approx(4.0)
    a = dst_agent.act([0.0, 0.0], z)
    assert isinstance(a, int) and 0 <= a < 4
    obs = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.1]])
    actions = dst_agent.act(obs, z)
    assert actions.dtype == np.int32 and actions.shape == (3,)
    q = dst_agent.q_values(obs, np.tile(z, (3, 1)))
    assert q.shape == (3, 4)
    assert np.array_equal(np.argmax(q, axis=1), actions)
    zr = dst_agent.reward_latent([1.0, 0.0])
    assert zr.shape == (16,)
    zf = dst_agent.reward_latent(reward=lambda o: float(o[0]))
    assert zf.shape == (16,) and np.all(np.isfinite(zf))


@pytest.mark.parametrize("obs, z, error", [
    ([0.0, 0.0, 0.0], np.zeros(16), ValueError),           # obs of the wrong length
    ([0.0, 0.0], np.zeros(15), ValueError),                # z of the wrong length
    (np.zeros((3, 2)), np.zeros((2, 16)), ValueError),     # z rows != obs rows
    (["a", "b"], np.zeros(16), TypeError),                 # strings
    ([0.0, 0.0], np.zeros(16, dtype=complex), TypeError),  # complex
    ([object(), 1], np.zeros(16), TypeError),              # objects
    (np.zeros((2, 2, 2)), np.zeros(16), ValueError),       # 3-D
])
def test_wrong_shapes_and_dtypes_raise(dst_agent, obs, z, error):
    with pytest.raises(error):
        dst_agent.act(obs, z)


def test_nan_observation_is_rejected(dst_agent):
    with pytest.raises(mofb.InvalidArgumentError, match="obs"):
        dst_agent.embed([np.nan, 0.0])


def test_params_and_their_errors():
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=8, f_hidden=16, b_hidden=16, params={"batch_size": 64})
    assert agent.get_param("batch_size") == 64
    assert set(agent.params) == {p["name"] for p in mofb.param_info()}
    with pytest.raises(mofb.RangeError, match="gamma"):
        agent.set_param("gamma", 2.0)
    with pytest.raises(ValueError):
        agent.set_param("gamma", 2.0)  # RangeError is a ValueError too
    with pytest.raises(mofb.NotFoundError, match="unknown hyperparameter 'nope'"):
        agent.get_param("nope")


def test_offline_training_from_transitions():
    agent = mofb.Agent.for_spaces(1, 2, z_dim=8, f_hidden=16, b_hidden=16,
                                  params={"batch_size": 8})
    with pytest.raises(mofb.StateError):
        agent.train_offline(5)
    obs = np.linspace(0, 1, 20).reshape(20, 1)
    agent.add_transitions(obs, np.arange(20) % 2, obs[::-1], np.zeros(20, dtype=int))
    agent.train_offline(10)
    assert agent.info["updates"] == 10 and agent.info["transitions"] == 20
    with pytest.raises(ValueError, match="actions has shape"):
        agent.add_transitions(obs, np.zeros(19, dtype=int), obs, np.zeros(20, dtype=int))
    with pytest.raises(TypeError, match="actions must hold integers"):
        agent.add_transitions(obs, np.zeros(20), obs, np.zeros(20, dtype=int))


def test_save_load_acts_identically(tmp_path, dst_agent):
    path = tmp_path / "agent.mofb"
    dst_agent.save(path)
    loaded = mofb.Agent.load(path)
    obs = np.random.default_rng(0).uniform(0, 1, size=(50, 2))
    z = dst_agent.embed(obs)
    assert np.array_equal(loaded.q_values(obs, z), dst_agent.q_values(obs, z))
    assert loaded.info == dst_agent.info


def test_load_errors(tmp_path):
    with pytest.raises(mofb.FileError, match="missing.mofb") as caught:
        mofb.Agent.load(tmp_path / "missing.mofb")
    assert isinstance(caught.value, OSError)
    bad = tmp_path / "bad.mofb"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(mofb.FileError):
        mofb.Agent.load(bad)


def test_checkpoint_written_by_the_cli_acts_identically(tmp_path, cli):
    """The CLI and Python train the same agent bit for bit from the same seed and options."""
    path = tmp_path / "cli.mofb"
    subprocess.run([cli, "pretrain", "--env", "dst-convex", "--steps", "1500", "--seed", "4",
                    "--encoding", "scaled", "--z-dim", "16", "--f-hidden", "32", "--b-hidden", "32",
                    "--set", "batch_size=32", "--set", "random_steps=500", "--threads", "1",
                    "-o", str(path), "--quiet"], check=True)
    from_cli = mofb.Agent.load(path)
    env = mofb.make("dst-convex")
    in_python = mofb.Agent(env, encoding="scaled", z_dim=16, f_hidden=32, b_hidden=32, seed=4,
                           params={"batch_size": 32, "random_steps": 500})
    in_python.train(env, 1500)
    obs = np.array([[r / 10, c / 10] for r in range(11) for c in range(11)])
    z = from_cli.embed(obs)
    assert np.array_equal(from_cli.embed(obs), in_python.embed(obs))
    assert np.array_equal(from_cli.q_values(obs, z), in_python.q_values(obs, z))
    assert np.array_equal(from_cli.act(obs, z), in_python.act(obs, z))
    assert from_cli.info["updates"] == in_python.info["updates"]


def test_closed_agent_and_repr(dst_agent):
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=8, f_hidden=16, b_hidden=16)
    assert "z_dim=8" in repr(agent)
    agent.close()
    assert repr(agent) == "<mofb.Agent closed>"
    with pytest.raises(mofb.StateError, match="closed"):
        agent.act([0, 0], np.zeros(8))
    with pytest.raises(TypeError, match="mofb.Env"):
        mofb.Agent("dst-convex")


def test_a_signal_handler_interrupts_training_promptly():
    """Ctrl-C works: the library calls back into Python every few milliseconds, where pending
    signal handlers run (SIGUSR1 stands in for SIGINT, so a late signal cannot end pytest)."""
    import signal

    class Interrupted(Exception):
        pass

    def handler(signum, frame):
        raise Interrupted()

    previous = signal.signal(signal.SIGUSR1, handler)
    env = mofb.make("dst-convex")
    agent = mofb.Agent(env, z_dim=8, f_hidden=16, b_hidden=16)
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGUSR1))
    try:
        timer.start()
        start = time.perf_counter()
        with pytest.raises(Interrupted):
            agent.train(env, 10**8)
        assert time.perf_counter() - start < 5
    finally:
        timer.cancel()
        signal.signal(signal.SIGUSR1, previous)
    assert 0 < agent.info["env_steps"] < 10**8
