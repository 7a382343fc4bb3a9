"""The plot scripts of `mofb-reproduce` (scripts/plot_*.py) on small hand-written results
files: every panel drawn, including an environment without a reference front (Mountain Car),
which the harder plot shows as the hypervolume itself."""
import json
import os
import subprocess
import sys

import pytest

pytest.importorskip("matplotlib")

SCRIPTS = os.path.join(os.environ.get("MOFB_SOURCE_DIR", "."), "scripts")


def role_runs(hv, ratio):
    return [{"candidates": 10 + seed, "hypervolume": hv + seed, "archive_hypervolume": hv + seed,
             "hypervolume_ratio": ratio, "archive_hypervolume_ratio": ratio, "recovered": 1,
             "archive_recovered": 1, "reference_size": 2} for seed in range(2)]


def harder_row(env, reference_hv):
    ratio = None if reference_hv is None else 0.5
    return {"environment": env, "encoding": "scaled", "objectives": 3, "pretrain_seconds": [1.0, 1.0],
            "reference_hypervolume": reference_hv,
            "points": [{"gaussians": g, "pretrained": role_runs(100.0 + g, ratio),
                        "control": role_runs(90.0 + g, ratio)} for g in (0, 16)]}


def test_harder_plot_draws_rows_with_and_without_a_reference_front(tmp_path):
    doc = {"format": "mofb-harder-benchmarks", "seeds": 2, "pretraining_steps": 300, "gamma": 0.99,
           "rows": [harder_row("maze-6x6-k2-s1", 200.0), harder_row("mo-mountaincar", None)]}
    source = tmp_path / "results_harder.json"
    source.write_text(json.dumps(doc))
    out = tmp_path / "plot.png"
    sys.path.insert(0, SCRIPTS)
    try:
        import plot_harder
    finally:
        sys.path.remove(SCRIPTS)
    fig = plot_harder.main(str(source), str(out))
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    panels = {ax.get_title(): ax for ax in fig.axes if ax.get_title()}
    assert set(panels) == {"maze-6x6-k2-s1", "mo-mountaincar (no reference front)"}
    for title, ax in panels.items():  # both roles, selected and archive: four curves each
        assert len(ax.lines) >= 4, title
    # Without a reference front the panel shows the hypervolume itself: the pretrained mean at
    # 16 Gaussians is 100 + 16 + 0.5 (seeds 0 and 1), the ratio panel's is 0.5.
    def plotted(title):
        return [float(y) for line in panels[title].lines for y in line.get_ydata()]
    assert 116.5 in plotted("mo-mountaincar (no reference front)")
    assert 0.5 in plotted("maze-6x6-k2-s1")


def test_harder_plot_refuses_other_files(tmp_path):
    source = tmp_path / "other.json"
    source.write_text(json.dumps({"format": "mofb-budget-curve"}))
    done = subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_harder.py"), str(source)],
                          capture_output=True, text=True)
    assert done.returncode != 0
    assert "not mofb harder-benchmark results" in done.stderr
