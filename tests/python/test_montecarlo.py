"""asvnav.montecarlo against asvnav montecarlo's summary.json on the same scenario, runs and
seed: the statistics are bit-identical for any thread count (eval/study.h), so every figure
but the timing (and the thread count) is the same, the whiteness of the residuals included."""
import json

import pytest

import asvnav
from conftest import SCENARIO, run_cli

SKIP = {"timing", "wall_time_s", "threads"}


def same(a, b, path=""):
    if isinstance(a, dict):
        assert isinstance(b, dict), path
        keys = (set(a) | set(b)) - SKIP
        for k in keys:
            assert k in a and k in b, path + "/" + k
            same(a[k], b[k], path + "/" + k)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    else:
        assert a == b or (a != a and b != b), (path, a, b)


def test_summary_matches_the_cli(tmp_path):
    run_cli("montecarlo", "--scenario", SCENARIO, "--runs", 2, "--seed", 11, "--threads", 2,
            "--no-figures", "--quiet", "--out", tmp_path)
    ref = json.load(open(tmp_path / "summary.json"))
    s = asvnav.montecarlo(SCENARIO, runs=2, seed=11, threads=1)
    assert s["runs"] == 2 and s["seed"] == 11
    same(s, ref)


def test_runs_must_be_positive():
    with pytest.raises(asvnav.UsageError, match="runs"):
        asvnav.montecarlo(SCENARIO, runs=0)
