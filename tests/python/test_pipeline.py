"""asvnav.filter_recording against asvnav filter's estimates.csv on the same recording and
files: the same pipeline (decoding, estimator, complementary filter, heave), so the same doubles
up to the file's printing."""
import numpy as np
import pytest

import asvnav
from conftest import g9, read_csv, run_cli

MODES = {"uninitialised": 0, "aided": 1, "dead_reckoning": 2, "initialising": 3}


@pytest.mark.parametrize("kind", ["ins", "ekf"])
def test_matches_asvnav_filter(raw_sim, tmp_path, kind):
    rec = raw_sim / "recording"
    run_cli("filter", "--recording", rec, "--estimator", kind, "--out", tmp_path)
    header, rows = read_csv(tmp_path / "estimates.csv")
    d = asvnav.filter_recording(rec, estimator=kind)
    n = len(rows)
    assert len(d["t"]) == n > 5000
    ours = np.column_stack([d["t"], d["eta"], d["nu"], d["sigma_eta"], d["sigma_nu"],
                            [MODES[m] for m in d["mode"]], d["time_since_fix_s"], d["nis_imu"],
                            d["nis_inclinometer"], d["nis_gnss_position"],
                            d["nis_gnss_heading"], d["nis_gnss_velocity"], d["cf_att"],
                            d["heave_m"]])
    assert ours.shape[1] == len(header)
    theirs = np.array([[float(c) for c in r] for r in rows])
    np.testing.assert_array_equal(np.vectorize(g9)(ours), theirs)
    assert d["counters"]["imu"]["applied"] > 5000
    assert d["stats"]["imu_samples"] >= n and d["stats"]["gnss_epochs"] > 100


def test_bad_inputs(raw_sim, tmp_path):
    with pytest.raises(asvnav.FileError, match="manifest"):
        asvnav.filter_recording(tmp_path)
    with pytest.raises(asvnav.Error, match="estimator"):
        asvnav.filter_recording(raw_sim / "recording", estimator="kalman")
    bad = tmp_path / "bad.yaml"
    bad.write_text("ekf:\n  Ts_s: -1\n")
    with pytest.raises(asvnav.ConfigError, match="Ts_s"):
        asvnav.filter_recording(raw_sim / "recording", config=bad)
