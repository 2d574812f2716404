"""asvnav.simulate against asvnav simulate's truth.csv on the same scenario and seed."""
import numpy as np

import asvnav
from conftest import SCENARIO, g9, read_csv, run_cli


def test_truth_matches_the_cli(tmp_path):
    run_cli("simulate", "--scenario", SCENARIO, "--seed", 3, "--out", tmp_path)
    header, rows = read_csv(tmp_path / "truth.csv")
    t = asvnav.simulate(SCENARIO, seed=3)
    n = len(rows)
    assert t["eta"].shape == (n, 6) and t["nu"].shape == (n, 6) and t["nu_dot"].shape == (n, 6)
    assert t["t"].shape == (n,) and t["seed"] == 3
    ours = np.column_stack([t["t"], t["eta"], t["nu"], t["nu_dot"], t["thrust_N"],
                            t["thruster_angle_rad"], t["throttle_lever_rad"]])
    assert ours.shape[1] == len(header)
    # The same doubles, up to the file's printing (%.9g): exact after the same rounding.
    theirs = np.array([[float(c) for c in r] for r in rows])
    np.testing.assert_array_equal(np.vectorize(g9)(ours), theirs)
    np.testing.assert_array_equal(t["t_ns"], np.arange(n) * 5_000_000)


def test_output_rate():
    t = asvnav.simulate(SCENARIO, output_rate_hz=10.0)
    assert t["t"][1] == 0.1 and len(t["t"]) == 301
