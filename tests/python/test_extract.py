"""Extraction from Python: the pipeline, late binding, utilities, background runs, results."""
import json
import threading

import numpy as np
import pytest

import mofb
import mofb.plot
from conftest import small_agent

FAST = dict(pool_episodes=16, gaussians=256)


def test_pretrain_then_extract_every_layout_zero_shot():
    # Selected points recovered with the library defaults (seeds 0 / 1 / 2, 2-core AMD EPYC):
    # convex 7 / 9 / 9, concave 5 / 6 / 7, mirrored 2 / 4 / 5. The mirrored layout's cells lie
    # beyond the coordinates the convex-trained scaled encoding saw, hence its lower floor.
    floors = {"dst-convex": 4, "dst-concave": 3, "dst-mirrored": 1}
    env = mofb.make("dst-convex")
    agent = small_agent(env, seed=0, steps=5000)
    for layout in ("dst-convex", "dst-concave", "dst-mirrored"):
        result = mofb.extract(agent, mofb.make(layout), weights=41, utility="chebyshev",
                              pool_episodes=64, gaussians=2048, threads=2)
        m = result.metrics["selected"]
        assert result.selected_front.shape[1] == 2 and m["reference_size"] == 10
        assert m["recovered"] >= floors[layout], (layout, m)
        assert result.reference_front.shape == (10, 2)
        assert m["hypervolume"] > 0 and np.isfinite(m["igd"])


def test_chebyshev_normalisation_by_name(dst_agent):
    # The archive normalisation (default) never selects fewer archive points than 1.0's over
    # every candidate on this agent; both runs see the same candidates and returns.
    runs = {}
    for name in ("archive", "all"):
        r = mofb.extract(dst_agent, mofb.make("dst-concave"), weights=41, utility="chebyshev",
                         normalisation=name, **FAST)
        runs[name] = r
    assert np.array_equal(runs["archive"].archive_front, runs["all"].archive_front)
    assert runs["archive"].metrics["selected"]["recovered"] >= runs["all"].metrics["selected"]["recovered"]


def test_paper_protocol_and_subsets(dst_agent):
    env = mofb.make("dst-concave")
    many = dict(pool_episodes=16, gaussians=4096)
    whole = mofb.extract(dst_agent, env, weights=41, **many)
    paper = mofb.extract(dst_agent, env, weights=41, protocol="paper", **many)
    # Each weight chooses from 96 of the candidates: fewer rollouts, never a better linear value.
    assert paper.info["env_steps"] < whole.info["env_steps"]
    values = lambda r: (r.weights * r.estimated).sum(axis=1)
    assert np.all(values(paper) <= values(whole) + 1e-9)
    again = mofb.extract(dst_agent, env, weights=41, protocol="paper", subset_size=96, **many)
    assert np.array_equal(again.latents, paper.latents)
    with pytest.raises(ValueError, match="protocol"):
        mofb.Job(dst_agent, env, protocol="papers")


def test_adaptive_search_budget_and_refinement(dst_agent):
    env = mofb.make("dst-convex")
    phases = set()
    with mofb.Job(dst_agent, env, strategy="adaptive", search_budget=40000, pool_episodes=16,
                  gaussians=64) as job:
        job.generate_weights(21)
        first = job.run(progress=lambda p: phases.add(p["phase"]))
        assert mofb.capi.MOFB_PHASE_SEARCH in phases
        assert 36000 <= first.info["env_steps"] <= 41000
        job.generate_weights(41)
        assert job.run().info["env_steps"] == 0  # late binding: selected from the cache
        job.set_search_budget(4000)
        refined = job.run()
        assert 0 < refined.info["env_steps"] <= 5000
        assert refined.info["num_candidates"] > first.info["num_candidates"]
    with mofb.Job(dst_agent, env, **FAST) as plain:
        with pytest.raises(mofb.InvalidArgumentError, match="adaptive"):
            plain.set_search_budget(1000)
    with pytest.raises(mofb.InvalidArgumentError, match="subset_size"):
        mofb.Job(dst_agent, env, strategy="adaptive", protocol="paper")


def test_result_arrays_and_dict(dst_agent):
    result = mofb.extract(dst_agent, mofb.make("dst-convex"), weights=11, **FAST)
    assert result.weights.shape == (11, 2)
    assert result.latents.shape == (11, 16)
    assert result.estimated.shape == result.evaluated.shape == (11, 2)
    assert result.objectives == (0, 1) and result.objective_names == ("treasure", "time")
    assert result.hv_reference.tolist() == [0.0, -25.0]
    assert set(result.fronts) == {"selected", "archive"}
    assert len(result.archive_front) >= 1
    text = json.dumps(result.to_dict())
    assert '"recovered"' in text and "ExtractionResult dst-convex: 11 weights" in repr(result)


def test_late_binding_reuses_the_cached_returns(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-concave"), **FAST) as job:
        job.generate_weights(11)
        first = job.run()
        assert first.info["env_steps"] > 0
        job.generate_weights(41)
        job.set_utility("chebyshev")
        second = job.run()
        assert second.info["env_steps"] == 0  # deterministic: no environment step
        assert second.weights.shape == (41, 2)
        job.set_weights([[0.5, 0.5], [1.0, 0.0]])
        assert job.run().weights.tolist() == [[0.5, 0.5], [1.0, 0.0]]


def test_python_utility_and_its_exception(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        job.generate_weights(5)
        calls = []

        def treasure_only(returns, weight):
            calls.append(1)
            return float(returns[0])

        job.set_utility(treasure_only)
        result = job.run()
        assert calls and np.all(result.evaluated[:, 0] == result.evaluated[0, 0])

        def broken(returns, weight):
            raise ArithmeticError("bad utility")

        job.set_utility(broken)
        with pytest.raises(ArithmeticError, match="bad utility"):
            job.run()


def test_objective_subset_on_fruit_tree():
    env = mofb.make("ftn-5")
    agent = small_agent(env, encoding="one_hot", steps=1500)
    result = mofb.extract(agent, env, objectives=[2, 3], weights=11, **FAST)
    assert result.objectives == (2, 3) and result.selected_front.shape[1] == 2
    assert result.estimated.shape[1] == 6
    assert result.reference_front.shape[1] == 2


def test_background_run_progress_and_cancel(dst_agent):
    job = mofb.Job(dst_agent, mofb.make("dst-convex"), pool_episodes=64, gaussians=20000)
    phases = set()
    job.start(progress=lambda p: phases.add(p["phase"]))
    with pytest.raises(mofb.StateError):
        job.run()  # already running
    job.cancel()
    with pytest.raises(mofb.CanceledError):
        job.wait()
    assert job.state == "canceled"
    job.close()
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        result = job.start().wait(timeout=120)
        assert result.metrics["selected"]["reference_size"] == 10
        assert job.progress["phase"] == "done"


def test_progress_returning_true_cancels(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        with pytest.raises(mofb.CanceledError):
            job.run(progress=lambda p: True)
        with pytest.raises(mofb.StateError):
            job.result()


def test_cancel_from_another_thread(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), pool_episodes=64, gaussians=50000) as job:
        timer = threading.Timer(0.2, job.cancel)
        timer.start()
        with pytest.raises(mofb.CanceledError):
            job.run()
        timer.join()


def test_results_before_a_run_and_bad_preferences(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        with pytest.raises(mofb.StateError):
            job.result()
        with pytest.raises(ValueError, match="weights has shape"):
            job.set_weights(np.ones((3, 3)))
        with pytest.raises(mofb.InvalidArgumentError):
            job.set_weights([[-1.0, 0.5]])
        with pytest.raises(mofb.RangeError):
            job.objectives = [0, 5]
        with pytest.raises(ValueError, match="scheme"):
            job.generate_weights(5, "spiral")
        with pytest.raises(ValueError, match="utility"):
            job.set_utility("quadratic")
    with pytest.raises(TypeError, match="unknown extraction option 'pool'"):
        mofb.Job(dst_agent, mofb.make("dst-convex"), pool=3)
    with pytest.raises(ValueError, match="normalisation is 'pareto'"):
        mofb.Job(dst_agent, mofb.make("dst-convex"), normalisation="pareto")
    with pytest.raises(mofb.RangeError, match="pool_size \\+ opts->gaussian_count"):
        mofb.Job(dst_agent, mofb.make("dst-convex"), gaussians=2**31)
    with pytest.raises(mofb.InvalidArgumentError, match="observation or action space|obs_dim"):
        mofb.Job(dst_agent, mofb.make("ftn-5"))


def test_export_and_plot(tmp_path, dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        job.generate_weights(11)
        result = job.run()
        job.export(tmp_path / "r.json")
        job.export(tmp_path / "r.csv", format="csv")
    doc = json.loads((tmp_path / "r.json").read_text())
    assert doc["format"] == "mofb-extraction-results" and len(doc["weights"]) == 11
    assert len((tmp_path / "r.csv").read_text().splitlines()) == 12
    figure = mofb.plot.fronts({"convex": result}, tmp_path / "fronts.png")
    assert (tmp_path / "fronts.png").stat().st_size > 5000
    assert figure.axes[0].get_xlabel() == "treasure"


def test_job_keeps_agent_and_env_alive(dst_agent):
    env = mofb.make("dst-convex")
    agent = small_agent(env, steps=600)
    job = mofb.Job(agent, env, **FAST)
    agent.close()
    env.close()
    assert job.run().weights.shape[0] == 11  # the default weights
    job.close()


def test_an_agent_borrowed_by_a_job_cannot_be_trained():
    env = mofb.make("dst-convex")
    agent = small_agent(env, steps=600)
    job = mofb.Job(agent, env, **FAST)
    with pytest.raises(mofb.StateError, match="borrowed by 1 extraction job"):
        agent.train(env, 100)
    with pytest.raises(mofb.StateError, match="borrowed"):
        agent.set_param("batch_size", 64)
    job.close()
    agent.train(env, 100)  # allowed again once the job is gone


def test_progress_callback_may_call_into_the_library(dst_agent):
    with mofb.Job(dst_agent, mofb.make("dst-convex"), **FAST) as job:
        snapshots = []

        def progress(p):
            snapshots.append((job.progress["phase"], job.state, mofb.make("ftn-5").reward_dim))

        job.run(progress)
        assert snapshots and all(s[1] == "running" and s[2] == 6 for s in snapshots)


def test_results_are_identical_for_any_thread_count(dst_agent):
    runs = [mofb.extract(dst_agent, mofb.make("dst-concave"), weights=21, threads=t,
                         pool_episodes=32, gaussians=1024) for t in (1, 2, 3)]
    for other in runs[1:]:
        assert np.array_equal(runs[0].latents, other.latents)
        assert np.array_equal(runs[0].selected_front, other.selected_front)


def test_waypoint_routes(dst_agent):
    env = mofb.make("dst-convex")
    with pytest.raises(mofb.errors.InvalidArgumentError, match="waypoint_max_hop"):
        mofb.Job(dst_agent, env, waypoint_hop=float("nan"))
    r = mofb.extract(dst_agent, env, weights=21, strategy="pool", pool_episodes=32,
                     pool_restarts=0.5, waypoint_hop=3)
    assert r.info["route_candidates"] > 0
    assert len(r.routes) == 21
    d = r.latents.shape[1]
    for route in r.routes:
        if route is None:
            continue
        assert route.latents.shape == (route.hops, d)
        assert route.waypoints.shape == (route.hops, 2)
        assert route.budgets.dtype == np.uint64 and np.all(route.budgets >= 2)
    plain = r.to_dict()
    json.dumps(plain)
    assert len(plain["routes"]) == 21


def test_select_discounted_takes_each_weights_best_discounted_estimate(dst_agent, tmp_path):
    """MOFB_JOB_SELECT_DISCOUNTED: every weight's selection maximises w . (discounted estimate)
    over the candidates, where the default maximises the undiscounted one; at gamma 0.5 on DST
    far treasures are worth little, so the two choices differ."""
    env = mofb.make("dst-convex")
    chosen = {}
    for discounted in (False, True):
        job = mofb.Job(dst_agent, env, pool_episodes=8, gaussians=64, gamma=0.5, seed=2,
                       select_discounted=discounted)
        job.set_weights([[1.0, 0.0], [0.7, 0.3], [0.4, 0.6]])
        count = job.plan()["candidates"]
        job.evaluate_range(0, count)
        values = job.export_range(0, count)
        job.run()
        path = tmp_path / f"{discounted}.json"
        job.export(path)
        doc = json.loads(path.read_text())
        assert doc["options"]["select_discounted"] is discounted
        returns = values[:, 2:4] if discounted else values[:, 0:2]
        for selection in doc["selections"]:
            w = np.array(selection["weight"])
            best = (returns @ w).max()
            assert returns[selection["candidate"]] @ w == pytest.approx(best, rel=1e-12)
        chosen[discounted] = [s["candidate"] for s in doc["selections"]]
        job.close()
    assert chosen[False] != chosen[True]
    with pytest.raises(TypeError, match="select_discounted must be a bool"):
        mofb.Job(dst_agent, env, select_discounted=1)


def test_every_name_the_package_accepts_is_the_librarys():
    # The package spells no name of its own: its tables come from mofb_enum_*, and a name it
    # accepts is one the CLI and exported reports use too. Only 1.1's strategy aliases remain.
    import importlib
    extract_module = importlib.import_module("mofb.extract")
    agent_module = importlib.import_module("mofb.agent")
    capi = mofb.capi
    for table, kind in ((extract_module.STRATEGIES, capi.MOFB_ENUM_CANDIDATE_STRATEGY),
                        (extract_module.WEIGHT_SCHEMES, capi.MOFB_ENUM_WEIGHT_SCHEME),
                        (extract_module._UTILITIES, capi.MOFB_ENUM_UTILITY_KIND),
                        (extract_module._EXPORTS, capi.MOFB_ENUM_EXPORT_FORMAT),
                        (extract_module._FRONTS, capi.MOFB_ENUM_FRONT_KIND),
                        (agent_module._ENCODINGS, capi.MOFB_ENUM_OBS_ENCODING)):
        for name, value in table.items():
            assert capi.mofb_enum_value(kind, name) == value, name
    for alias, name in extract_module._STRATEGY_ALIASES.items():
        assert name in extract_module.STRATEGIES, alias


def test_an_exported_report_names_a_strategy_python_accepts(dst_agent, tmp_path):
    env = mofb.make("dst-convex")
    job = mofb.Job(dst_agent, env, strategy="pool+gaussian", gaussians=8)  # 1.1's alias
    job.generate_weights(5)
    job.run()
    job.export(tmp_path / "r.json")
    import json
    strategy = json.loads((tmp_path / "r.json").read_text())["options"]["strategy"]
    assert strategy == "pool_plus_gaussian"
    mofb.Job(dst_agent, env, strategy=strategy, gaussians=8)  # accepted as written
