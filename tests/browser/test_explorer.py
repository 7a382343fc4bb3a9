"""The front explorer (MOFB_EXPORT_HTML) in a real browser: Debian's headless Chromium driven
through Selenium. Each page must load with no console error, draw exactly the fronts of the
job's JSON, and re-select for any weights what the library selects for them (the Python job
from its cache, and `mofb extract` when the page's number fields are typed into). Screenshots
of each page kind go to MOFB_SCREENSHOT_DIR (docs/explorer.md shows them).

Skipped, with the reason, only where Chromium, its driver or Selenium is not installed
(scripts/setup-debian.sh installs them)."""
import json
import os
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest

import mofb

webdriver = pytest.importorskip("selenium.webdriver", reason="python3-selenium is not installed")
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver")
SCREENSHOTS = pathlib.Path(os.environ.get("MOFB_SCREENSHOT_DIR", "explorer-screenshots"))

if CHROMIUM is None or DRIVER is None:
    pytest.skip("chromium and chromium-driver are not installed", allow_module_level=True)


@pytest.fixture(scope="module")
def browser():
    options = Options()
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1280,1800"):
        options.add_argument(arg)
    options.binary_location = CHROMIUM
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield driver
    driver.quit()


def small_agent(env, seed, steps=3000):
    agent = mofb.Agent(env, encoding="scaled", z_dim=16, f_hidden=32, b_hidden=32, seed=seed,
                       params={"batch_size": 32, "random_steps": 500})
    agent.train(env, steps)
    return agent


def page_data(path):
    text = pathlib.Path(path).read_text()
    return json.loads(re.search(r'id="mofb-data">(.*?)</script>', text, re.S).group(1))


def open_page(browser, path):
    browser.get_log("browser")  # drop what an earlier page logged
    browser.get(pathlib.Path(path).resolve().as_uri())
    assert browser.execute_script("return window.mofbExplorer && window.mofbExplorer.ready") is True
    errors = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]
    assert errors == [], errors


def as_set(points):
    return sorted(tuple(round(v, 12) for v in p) for p in points)


def exported(job, tmp_path):
    """The job's last run as its JSON export."""
    path = tmp_path / "results.json"
    job.export(path)
    return json.loads(path.read_text())


def library_selections(job, tmp_path):
    return [s["candidate"] for s in exported(job, tmp_path)["selections"]]


@pytest.fixture(scope="module")
def jobs(tmp_path_factory):
    """One pretrained agent and job per DST layout and Fruit Tree."""
    out = {}
    for seed, name in enumerate(("dst-convex", "dst-concave", "dst-mirrored", "ftn-6")):
        env = mofb.make(name)
        agent = small_agent(env, seed=seed + 1)
        out[name] = (env, agent, mofb.Job(agent, env, gaussians=512))
    return out


@pytest.mark.parametrize("name", ["dst-convex", "dst-concave", "dst-mirrored", "ftn-6"])
@pytest.mark.parametrize("count", [41, 121])
def test_the_page_draws_the_json_fronts_and_reselects_as_the_library(browser, jobs, tmp_path, name, count):
    env, agent, job = jobs[name]
    if name == "ftn-6":
        job.generate_weights(count, scheme="random", seed=count)
    else:
        job.generate_weights(count)
    job.set_utility("linear")
    job.run()
    page = tmp_path / "page.html"
    job.to_html(page)
    results = exported(job, tmp_path)
    open_page(browser, page)
    explorer = "window.mofbExplorer"
    for layer in ("selected", "archive", "reference"):
        drawn = browser.execute_script(f"return {explorer}.drawnPoints('{layer}')")
        assert as_set(drawn) == as_set(results["fronts"][layer]), layer
    # The job's own weights: the page's rule gives the job's selections.
    weights = results["weights"]
    page_choice = browser.execute_script(f"return {explorer}.selectAll(arguments[0], {{kind: 'linear'}})",
                                         weights)
    assert page_choice == [s["candidate"] for s in results["selections"]]
    # New weights, re-selected by the library from its cache (no env step) and by the page.
    rng = np.random.default_rng(count)
    fresh = rng.dirichlet(np.ones(job.info["num_objectives"]), size=25)
    fresh[0] = 0.0
    fresh[0, 0] = 1.0  # a corner, where ties are broken toward the non-dominated candidate
    job.set_weights(fresh)
    job.run()
    assert job.info["last_run_env_steps"] == 0
    page_choice = browser.execute_script(f"return {explorer}.selectAll(arguments[0], {{kind: 'linear'}})",
                                         fresh.tolist())
    assert page_choice == library_selections(job, tmp_path)
    # The automatic Chebyshev utility: the page derives the library's reference and scales.
    job.set_utility("chebyshev")
    job.run()
    page_choice = browser.execute_script(f"return {explorer}.selectAll(arguments[0], {explorer}.automaticChebyshev())",
                                         fresh.tolist())
    assert page_choice == library_selections(job, tmp_path)


def test_typed_weights_select_what_mofb_extract_selects(browser, tmp_path):
    cli = os.environ.get("MOFB_CLI")
    if not cli:
        pytest.skip("MOFB_CLI is not set (run through ctest)")
    env = mofb.make("dst-concave")
    agent = small_agent(env, seed=7)
    checkpoint = tmp_path / "agent.mofb"
    agent.save(checkpoint)
    common = [cli, "extract", "--agent", str(checkpoint), "--env", "dst-concave", "-q"]
    subprocess.run(common + ["--weights", "41", "--html", str(tmp_path / "page.html")], check=True)
    subprocess.run(common + ["--weights", "9", "--json", str(tmp_path / "nine.json")], check=True)
    nine = json.loads((tmp_path / "nine.json").read_text())
    open_page(browser, tmp_path / "page.html")
    for selection in nine["selections"]:
        for i, value in enumerate(selection["weight"]):
            field = browser.find_element(By.ID, f"w-number-{i}")
            # Selected, typed over and committed with Tab, as a user does.
            field.send_keys(Keys.CONTROL, "a")
            field.send_keys(repr(value) + Keys.TAB)
        text = browser.find_element(By.ID, "choice").text
        chosen = int(re.search(r"selects candidate (\d+)", text).group(1))
        assert chosen == selection["candidate"], (selection["weight"], text)
        range_value = float(browser.find_element(By.ID, "w-range-0").get_attribute("value"))
        assert range_value == pytest.approx(min(1.0, selection["weight"][0]), abs=1e-3)
    # The sliders moved with the keyboard (steps of 0.001) to (0.25, 0.75), one of the nine.
    target = next(s for s in nine["selections"] if s["weight"] == [0.25, 0.75])
    for i, value in enumerate(target["weight"]):
        slider = browser.find_element(By.ID, f"w-range-{i}")
        slider.send_keys(Keys.HOME + Keys.ARROW_RIGHT * round(value * 1000))
        assert float(slider.get_attribute("value")) == value
    text = browser.find_element(By.ID, "choice").text
    assert "Weight (0.25, 0.75)" in text, text
    assert int(re.search(r"selects candidate (\d+)", text).group(1)) == target["candidate"]


def test_a_16384_candidate_page_is_small_fast_and_reselects_121_weights_quickly(browser, tmp_path):
    env = mofb.make("dst-convex")
    agent = small_agent(env, seed=3)
    job = mofb.Job(agent, env, gaussians=16384)
    job.generate_weights(121)
    job.run()
    assert job.info["num_candidates"] >= 16384
    page = tmp_path / "large.html"
    job.to_html(page)
    size = page.stat().st_size
    assert size < 2 * 1024 * 1024, size
    open_page(browser, page)
    load_ms = browser.execute_script("return window.mofbExplorer.loadMs")
    assert load_ms < 1000, load_ms
    report = browser.execute_script("return window.mofbExplorer.reselectAll()")
    assert report["same"] == 121
    assert report["ms"] < 50, report
    print(f"RESULT explorer_16384 bytes={size} load_ms={load_ms:.0f} reselect_121_ms={report['ms']:.2f}")


def screenshot(browser, path, name):
    open_page(browser, path)
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    target = SCREENSHOTS / f"explorer-{name}.png"
    # The whole page: the window grows to the document's height for the capture.
    height = browser.execute_script("return document.documentElement.scrollHeight")
    browser.set_window_size(1280, min(height + 40, 6000))
    browser.save_screenshot(str(target))
    browser.set_window_size(1280, 1800)
    assert target.stat().st_size > 20000  # a drawn page, not a blank one


def test_each_page_kind_draws_and_is_captured(browser, jobs, tmp_path):
    # Two objectives on a grid: the scatter and the path on the map.
    env, agent, job = jobs["dst-convex"]
    job.set_utility("linear")
    job.generate_weights(41)
    job.run()
    job.to_html(tmp_path / "dst.html")
    screenshot(browser, tmp_path / "dst.html", "grid-two-objectives")
    assert browser.find_elements(By.CSS_SELECTOR, "#trace svg.map polyline.path")
    # Six objectives on a tree: the scatter matrix, parallel coordinates and the tree path.
    env, agent, job = jobs["ftn-6"]
    job.set_utility("linear")
    job.generate_weights(121, scheme="random", seed=1)
    job.run()
    job.to_html(tmp_path / "tree.html")
    screenshot(browser, tmp_path / "tree.html", "tree-six-objectives")
    assert len(browser.find_elements(By.CSS_SELECTOR, "#plots svg.scatter")) == 6 * 5
    assert browser.find_elements(By.CSS_SELECTOR, "#plots svg.parallel path.line.selected")
    # No map (continuous states): the returns over time.
    env = mofb.make("mo-mountaincar")
    agent = small_agent(env, seed=2, steps=2000)
    job = mofb.Job(agent, env, gaussians=64)
    job.generate_weights(21, scheme="random", seed=2)
    job.run()
    job.to_html(tmp_path / "car.html")
    screenshot(browser, tmp_path / "car.html", "returns-over-time")
    assert browser.find_elements(By.CSS_SELECTOR, "#trace svg.returns polyline")
    assert not browser.find_elements(By.CSS_SELECTOR, "#trace svg.map")


def test_bad_exports_fail_clearly_and_leave_the_old_file(tmp_path):
    env = mofb.make("dst-convex")
    agent = small_agent(env, seed=4, steps=1000)
    job = mofb.Job(agent, env)
    with pytest.raises(mofb.StateError, match="has not run"):
        job.to_html(tmp_path / "never.html")
    assert not (tmp_path / "never.html").exists()
    job.generate_weights(11)
    job.run()
    with pytest.raises(mofb.Error):
        job.to_html(tmp_path / "missing-dir" / "page.html")
    old = tmp_path / "page.html"
    old.write_text("old")
    # A path whose directory is a file cannot be written, even by root; the old page stays.
    (tmp_path / "plain-file").write_text("x")
    with pytest.raises(mofb.Error):
        job.to_html(tmp_path / "plain-file" / "page.html")
    assert old.read_text() == "old"
    job.to_html(old)
    assert old.read_text().startswith("<!DOCTYPE html>")
