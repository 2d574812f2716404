"""asvnav.simulate against asvnav simulate's truth.csv and --raw recording on the same scenario
and seed, with the scenario as a file or a dict."""
import json

import numpy as np
import pytest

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


# SCENARIO as a dict in the scenario file's schema (tests/data/montecarlo-30s.yaml, key by key).
SCENARIO_DICT = {
    "name": "reference-calm-30s",
    "duration_s": 30.0,
    "rate_hz": 2000.0,
    "seed": 7,
    "initial": {"position_n_m": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0],
                "velocity_b_m_per_s": [0.0, 0.0, 0.0],
                "angular_velocity_b_deg_per_s": [0.0, 0.0, 0.0]},
    "inputs": [{"t_start_s": 0.0, "thrust_N": 30.0, "thruster_angle_deg": 36.0},
               {"t_start_s": 20.0, "thrust_N": 0.0, "thruster_angle_deg": 36.0}],
    "current_n_m_per_s": [0.0, 0.0, 0.0],
}


def read_index(path):
    """A recording's time index (docs/sensors.md, "Recordings"): chunk times and offsets."""
    b = path.read_bytes()
    assert b[:8] == b"ASVIDX01"
    rec = np.frombuffer(b[8:], dtype="<i8").reshape(-1, 2)
    return rec[:, 1], rec[:, 0]


DEVICE_FILES = {"stim300": "stim300.bin", "gnss": "gnss.nmea", "encoders": "encoders.txt"}


def test_scenario_dict_is_the_file():
    a = asvnav.simulate(SCENARIO)
    b = asvnav.simulate(SCENARIO_DICT)
    c = asvnav.simulate({**SCENARIO_DICT, "current_n_m_per_s": np.zeros(3)})  # numpy values
    for k in ("t_ns", "eta", "nu", "nu_dot", "thrust_N"):
        np.testing.assert_array_equal(a[k], b[k])
        np.testing.assert_array_equal(a[k], c[k])
    assert b["scenario"] == "reference-calm-30s" and b["seed"] == 7


def test_bad_scenario_dict():
    # The loader's checks, with the key named, as for a file.
    with pytest.raises(asvnav.ConfigError, match="durration_s"):
        asvnav.simulate({**SCENARIO_DICT, "durration_s": 1.0})
    with pytest.raises(asvnav.ConfigError, match="duration_s"):
        asvnav.simulate({k: v for k, v in SCENARIO_DICT.items() if k != "duration_s"})
    with pytest.raises(asvnav.ConfigError, match="rate_hz"):
        asvnav.simulate({**SCENARIO_DICT, "rate_hz": float("nan")})
    with pytest.raises(TypeError, match="object"):
        asvnav.simulate({**SCENARIO_DICT, "name": object()})


def test_raw_streams_are_the_cli_recording(raw_sim):
    t = asvnav.simulate(SCENARIO, raw=True)
    rec = raw_sim / "recording"
    for dev, f in DEVICE_FILES.items():
        r = t["raw"][dev]
        assert r["data"] == (rec / f).read_bytes(), dev
        times, offsets = read_index(rec / (f + ".idx"))
        np.testing.assert_array_equal(r["chunk_t_ns"], times)
        np.testing.assert_array_equal(r["chunk_offset"], offsets)
    assert "raw" not in asvnav.simulate(SCENARIO, output_rate_hz=10.0)


def test_recording_folder_is_the_cli_recording(raw_sim, tmp_path):
    out = tmp_path / "rec"
    asvnav.simulate(SCENARIO, recording=out)
    for f in DEVICE_FILES.values():
        assert (out / f).read_bytes() == (raw_sim / "recording" / f).read_bytes(), f
        assert (out / (f + ".idx")).read_bytes() == (raw_sim / "recording" / (f + ".idx")).read_bytes()
    # The folder carries its truth: asvnav filter compares with it, as on the CLI's recording.
    stats = []
    for rec in (out, raw_sim / "recording"):
        dst = tmp_path / ("f" + str(len(stats)))
        run_cli("filter", "--recording", rec, "--out", dst)
        stats.append(json.load(open(dst / "summary.json")))
    assert stats[0]["truth_epochs"] == stats[1]["truth_epochs"] > 5000
    for k in ("roll_error_p95_deg", "horizontal_error_p95_m", "heave_error_rms_m"):
        assert stats[0][k] == stats[1][k], k


def test_bad_sensor_file_for_raw(tmp_path):
    with pytest.raises(asvnav.FileError, match="nope.yaml"):
        asvnav.simulate(SCENARIO, raw=True, stim300=tmp_path / "nope.yaml")
