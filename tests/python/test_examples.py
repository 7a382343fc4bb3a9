"""The Python examples run as written (at small budgets)."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run(script, *args):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *args], check=True,
                          capture_output=True, text=True, env=os.environ).stdout


def test_dst_pretrain_extract_plot(tmp_path):
    out = run("dst_pretrain_extract_plot.py", "--steps", "5000", "--weights", "21",
              "--gaussians", "1024", "--threads", "2", "--out", str(tmp_path))
    for layout in ("dst-convex", "dst-concave", "dst-mirrored"):
        assert layout in out
    assert (tmp_path / "dst_fronts.png").stat().st_size > 10000
    assert "figure: " in out


def test_custom_env_example():
    out = run("custom_env.py", "--steps", "4000")
    assert "recovered 5 of the 5 Pareto-optimal trees" in out


def test_gymnasium_env_example():
    out = run("gymnasium_env.py", "--steps", "6000", "--gaussians", "512")
    assert "the same fronts through both" in out


def test_vector_grid_example():
    out = run("vector_grid.py", "--steps", "6000", "--gaussians", "1024")
    assert "the same fronts through both" in out
