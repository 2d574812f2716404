"""The INS and the EKF stepwise from Python against asvnav filter on the same recording: fed the
same measurements in the same order, the estimates are the program's (estimates.csv), and the
INS's covariance and state are consistent with them."""
import os
import sys

import numpy as np
import pytest

import asvnav
from conftest import SOURCE_DIR, g9, read_csv, run_cli

sys.path.insert(0, os.path.join(SOURCE_DIR, "examples"))
from filter_recording import run_estimator  # noqa: E402

MODES = {"uninitialised": 0, "aided": 1, "dead_reckoning": 2, "initialising": 3}


# A filter file of its own (keys over the sensor files' values, as asvnav filter --config):
# the INS without the inclinometer and the model aiding, the EKF with ten times the process
# noise of its position.
CONFIGS = {"ins": "ins:\n  use_inclinometer: false\n  model_aiding:\n    enabled: false\n",
           "ekf": "ekf:\n  process_noise:\n    pos_m_per_sqrt_s: 0.02\n"}


@pytest.mark.parametrize("config", [False, True], ids=["defaults", "config"])
@pytest.mark.parametrize("kind", ["ins", "ekf"])
def test_stepwise_matches_asvnav_filter(raw_sim, tmp_path, kind, config):
    rec = raw_sim / "recording"
    args = ["filter", "--recording", rec, "--estimator", kind, "--out", tmp_path]
    cfg = None
    if config:
        cfg = tmp_path / "filter.yaml"
        cfg.write_text(CONFIGS[kind])
        args += ["--config", cfg]
    run_cli(*args)
    header, rows = read_csv(tmp_path / "estimates.csv")
    est = asvnav.Ins(config=cfg) if kind == "ins" else asvnav.Ekf(config=cfg)
    assert est.name == kind
    e = run_estimator(est, asvnav.recording_measurements(rec))
    assert len(e) == len(rows) > 1000
    cols = ["t_s"] + header[1:25] + ["mode", "time_since_fix_s", "nis_imu", "nis_inclinometer",
                                     "nis_gnss_position", "nis_gnss_heading",
                                     "nis_gnss_velocity"]
    idx = [header.index(c) for c in cols]
    theirs = np.array([[float(r[j]) for j in idx] for r in rows])
    ours = np.array([[x["t_ns"] * 1e-9, *x["x"][:12], *x["sigma"][:12], MODES[x["mode"]],
                      x["time_since_fix_s"], x["nis_imu"], x["nis_inclinometer"],
                      x["nis_gnss_position"], x["nis_gnss_heading"], x["nis_gnss_velocity"]]
                     for x in e])
    # The same doubles up to the file's printing (%.9g): exact after the same rounding.
    np.testing.assert_array_equal(np.vectorize(g9)(ours), theirs)
    c = est.counters()
    assert c["imu"]["received"] == len(asvnav.recording_measurements(rec)["imu"]["t_ns"])
    if config:  # the file's keys are used: the estimates are not those of the defaults
        default = run_estimator(asvnav.Ins() if kind == "ins" else asvnav.Ekf(),
                                asvnav.recording_measurements(rec))
        assert any(not np.array_equal(a["sigma"][:12], b["sigma"][:12])
                   for a, b in zip(e, default))
    if kind == "ins":
        assert (c["inclinometer"]["applied"] == 0) == config


def test_ins_state_and_covariance(raw_sim):
    ins = asvnav.Ins()
    e = run_estimator(ins, asvnav.recording_measurements(raw_sim / "recording"))[-1]
    P = ins.P()
    assert P.shape == (31, 31)
    np.testing.assert_array_equal(P, P.T)
    # The correlated GNSS error's three states (the last) are left out by default: zero rows and
    # columns; the others are positive definite.
    np.testing.assert_array_equal(P[28:, :], 0)
    assert np.linalg.eigvalsh(P[:28, :28]).min() > 0
    s = ins.state()
    assert s["q_nb"].shape == (4,) and s["R_nb"].shape == (3, 3)
    assert abs(np.linalg.norm(s["q_nb"]) - 1) < 1e-12
    np.testing.assert_allclose(s["R_nb"] @ s["R_nb"].T, np.eye(3), atol=1e-12)
    # The estimate's attitude sigmas are the error covariance's (the attitude error is a
    # rotation vector on the body side; the Euler angles' sigma follows through their Jacobian,
    # which is the identity for roll and pitch near level, so within the boat's few degrees).
    att = np.sqrt(np.diag(P)[6:9])
    assert np.all(e["sigma"][3:5] > 0.5 * att[:2]) and np.all(e["sigma"][3:5] < 2 * att[:2])
    assert ins.mode == "aided" and ins.time_ns == e["t_ns"]


def test_static_boat():
    # A boat at rest, level, heading 40 deg: IMU and inclinometer at 200 Hz, RTK fixes with
    # heading at 10 Hz. The filter starts with the first fix with a heading after an
    # inclinometer sample (filter/ins.h), and then holds still within its own sigmas.
    heading = np.radians(40.0)
    for est in (asvnav.Ins(), asvnav.Ekf()):
        # Before an inclinometer sample a fix is kept for the initialisation only.
        assert est.process_gnss(0, "rtk_fixed", p_n=[0, 0, 0], heading_rad=heading) == (
            "not_initialised")
        assert not est.initialised and est.estimate()["mode"] == "uninitialised"
        for k in range(1, 2001):  # 10 s
            t = k * 5_000_000
            est.process_imu(t, [0.0, 0.0, 0.0], [0.0, 0.0, -9.81])
            est.process_inclinometer(t, 0.0, 0.0)
            if k % 20 == 0:
                est.process_gnss(t, "rtk_fixed", p_n=[0, 0, 0], heading_rad=heading,
                                 v_n=[0.0, 0.0])
        assert est.initialised
        e = est.estimate()
        assert e["t_ns"] == 2000 * 5_000_000
        err = np.array([e["eta"][3], e["eta"][4], e["eta"][5] - heading, *e["nu"][:3]])
        sig = e["sigma"][[3, 4, 5, 6, 7, 8]]
        assert np.all(np.isfinite(sig)) and np.all(np.abs(err) < 4 * sig), (est.name, err, sig)
        c = est.counters()
        assert c["imu"]["received"] == 2000 and c["gnss_heading"]["applied"] > 50
