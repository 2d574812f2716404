"""asvnav's exceptions reach Python as asvnav.Error subclasses (each also the Python exception of
its kind) with the C++ message, the one the program prints for the same input."""
import subprocess

import numpy as np
import pytest

import asvnav
from conftest import BIN, SCENARIO


def cli_error(*args):
    """The program's one-line error message for these arguments (exit status 1 or 2)."""
    r = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    assert r.returncode in (1, 2), r
    return r.stderr.strip().splitlines()[-1]


def test_missing_scenario_is_a_file_error(tmp_path):
    path = str(tmp_path / "absent.yaml")
    with pytest.raises(asvnav.FileError) as e:
        asvnav.simulate(path)
    assert isinstance(e.value, OSError) and isinstance(e.value, asvnav.Error)
    assert str(e.value) in cli_error("simulate", "--scenario", path, "--out", tmp_path / "o")


def test_bad_scenario_key_is_a_config_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(SCENARIO).read() + "no_such_key: 1\n")
    with pytest.raises(asvnav.ConfigError) as e:
        asvnav.simulate(str(bad))
    assert isinstance(e.value, ValueError)
    assert "no_such_key" in str(e.value)
    assert str(e.value) in cli_error("simulate", "--scenario", bad, "--out", tmp_path / "o")


def test_bad_filter_config_is_a_config_error(tmp_path):
    bad = tmp_path / "filter.yaml"
    bad.write_text("ekf:\n  no_such_key: 1\n")
    with pytest.raises(asvnav.ConfigError, match="no_such_key"):
        asvnav.Ins(config=str(bad))
    with pytest.raises(asvnav.ConfigError, match="no_such_key"):
        asvnav.Ekf(config=str(bad))
    with pytest.raises(asvnav.FileError):
        asvnav.Ins(config=str(tmp_path / "absent.yaml"))


def test_allan_errors():
    with pytest.raises(asvnav.DomainError) as e:
        asvnav.allan_deviation(np.array([1.0, np.nan] * 10))
    assert isinstance(e.value, ValueError)
    with pytest.raises(asvnav.UsageError):
        asvnav.allan_deviation(np.ones(5))
    with pytest.raises(asvnav.UsageError):
        asvnav.allan_deviation(np.arange(100.0), spacing="weekly")
    with pytest.raises(ValueError, match="1-D"):
        asvnav.allan_deviation(np.ones((10, 10)))


def test_whiteness_of_a_constant_is_a_domain_error():
    with pytest.raises(asvnav.DomainError):
        asvnav.whiteness(np.ones(100), lags=[5], acf_lags=5)


def test_decoder_options(tmp_path):
    with pytest.raises(asvnav.UsageError, match="unsupported identifier"):
        asvnav.decode_stim300(b"", datagram=0x95)
    with pytest.raises(asvnav.UsageError, match="acc_range"):
        asvnav.decode_stim300(b"", acc_range=7)
    with pytest.raises(asvnav.UsageError, match="gyro"):
        asvnav.decode_stim300(b"", gyro="fast")


def test_estimator_inputs():
    ins = asvnav.Ins()
    with pytest.raises(ValueError, match="gyro"):
        ins.process_imu(0, [0, 0], [0, 0, -9.8])
    with pytest.raises(asvnav.UsageError, match="quality"):
        ins.process_gnss(0, "excellent")
