"""Shared fixtures of the Python module's tests (tests/CMakeLists.txt runs each file with
/usr/bin/python3 -m pytest, PYTHONPATH at the module's build folder, ASVNAV_BIN the program and
ASVNAV_SOURCE_DIR the source tree)."""
import csv
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get(
    "ASVNAV_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BIN = os.environ.get("ASVNAV_BIN", os.path.join(SOURCE_DIR, "build", "release", "bin", "asvnav"))
DATA = os.path.join(SOURCE_DIR, "tests", "data")
# The 30 s reference scenario of the Monte Carlo CLI tests (thrust cut at 20 s).
SCENARIO = os.path.join(DATA, "montecarlo-30s.yaml")


def run_cli(*args, **kw):
    """Runs the asvnav program; returns its CompletedProcess (text, stdout and stderr kept)."""
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True, check=True,
                          **kw)


def read_csv(path):
    """The header and the rows (cells as strings) of one of asvnav's CSV files."""
    with open(path) as f:
        r = csv.reader(f)
        header = next(r)
        return header, list(r)


def g9(v):
    """A double as asvnav's CSV files print it (%.9g), read back: the file's precision."""
    return float("%.9g" % v)


@pytest.fixture(scope="session")
def raw_sim(tmp_path_factory):
    """asvnav simulate --raw on SCENARIO: the folder with truth.csv and recording/."""
    out = tmp_path_factory.mktemp("sim")
    run_cli("simulate", "--scenario", SCENARIO, "--raw", "--out", out)
    return out
