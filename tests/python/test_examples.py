"""Every script of examples/ runs and writes its figure (a PNG) into a temporary folder."""
import os
import subprocess
import sys

from conftest import DATA, SCENARIO, SOURCE_DIR

EXAMPLES = os.path.join(SOURCE_DIR, "examples")


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *map(str, args)],
                       capture_output=True, text=True, env=os.environ.copy())
    assert r.returncode == 0, r.stderr
    return r.stdout


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_simulate_plot(tmp_path):
    assert "6001 samples" in run("simulate_plot.py", SCENARIO, tmp_path, 4)
    assert is_png(tmp_path / "truth.png")


def test_filter_recording(raw_sim, tmp_path):
    for kind in ("ins", "ekf"):
        assert "epochs" in run("filter_recording.py", raw_sim / "recording", tmp_path / kind, kind)
        assert is_png(tmp_path / kind / "attitude.png")


def test_allan_plot(tmp_path):
    run("allan_plot.py", os.path.join(DATA, "allan", "PHASE.DAT"), 1.0, tmp_path, "--phase")
    assert is_png(tmp_path / "allan.png")


def test_every_example_is_tested():
    scripts = sorted(f for f in os.listdir(EXAMPLES) if f.endswith(".py"))
    assert scripts == ["allan_plot.py", "filter_recording.py", "simulate_plot.py"]
