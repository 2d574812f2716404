"""The decoders against asvnav decode --json on the same bytes (a simulated recording's STIM300
and NMEA streams and the gpsd test logs)."""
import json
import os

import numpy as np
import pytest

import asvnav
from conftest import DATA, run_cli


def cli_json(kind, path):
    lines = run_cli("decode", kind, "--json", path).stdout.splitlines()
    return [json.loads(l) for l in lines]


def test_stim300_matches_the_cli(raw_sim):
    path = raw_sim / "recording" / "stim300.bin"
    d = asvnav.decode_stim300(path.read_bytes())
    ref = cli_json("stim300", path)
    n = len(ref)
    assert n > 50000 and d["stats"]["frames_accepted"] == n
    assert d["stats"]["bytes_in"] == os.path.getsize(path)
    # JSON numbers are the doubles written to 17 digits: exact.
    np.testing.assert_array_equal(d["gyro"], [r["gyro_rad_per_s"] for r in ref])
    np.testing.assert_array_equal(d["acc"], [r["acc_m_per_s2"] for r in ref])
    np.testing.assert_array_equal(d["incl"], [r["incl_m_per_s2"] for r in ref])
    np.testing.assert_array_equal(d["counter"], [r["counter"] for r in ref])
    np.testing.assert_array_equal(d["latency_us"], [r["latency_us"] for r in ref])
    np.testing.assert_array_equal(d["valid"], [r["valid"] for r in ref])
    for k in ("status_gyro", "status_acc", "status_incl"):
        np.testing.assert_array_equal(d[k], [r[k] for r in ref])
    assert "temp_gyro" not in d  # 0x93 carries no temperatures


def test_stim300_counts_corruption(raw_sim):
    b = bytearray((raw_sim / "recording" / "stim300.bin").read_bytes()[: 38 * 100])
    b[38 * 10 + 5] ^= 0xFF  # one datagram's CRC fails
    d = asvnav.decode_stim300(bytes(b))
    assert d["stats"]["frames_accepted"] == 99 and d["stats"]["crc_failures"] >= 1
    assert d["stats"]["counter_gaps"] == 1 and d["stats"]["samples_lost"] == 1


@pytest.mark.parametrize("name", ["hemi.log", "nmea-rtk.log", "ericsson-gru04.log"])
def test_nmea_matches_the_cli(name):
    path = os.path.join(DATA, "gpsd", name)
    with open(path, "rb") as f:
        d = asvnav.decode_nmea(f.read())
    ref = cli_json("nmea", path)
    assert len(ref) > 0 and d["records"] == ref
    assert d["stats"]["accepted"] == len(ref)


def test_nmea_of_a_recording(raw_sim):
    path = raw_sim / "recording" / "gnss.nmea"
    d = asvnav.decode_nmea(path.read_bytes())
    assert d["records"] == cli_json("nmea", path)
    assert d["stats"]["lines"] == d["stats"]["accepted"] > 0


def test_parse_nmea_one_line():
    # The NMEA 0183 GGA example (checksum 47): 48 07.038' N, 11 31.000' E, 545.4 m.
    g = asvnav.parse_nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47")
    assert g["sentence"] == "GGA" and g["talker"] == "GP" and g["satellites"] == 8
    assert g["lat_deg"] == pytest.approx(48 + 7.038 / 60, abs=1e-12)
    assert g["lon_deg"] == pytest.approx(11 + 31.0 / 60, abs=1e-12)
    assert g["alt_msl_m"] == 545.4 and g["time_utc"] == "12:35:19.000"
    with pytest.raises(ValueError, match="bad_checksum"):
        asvnav.parse_nmea("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48")


def chunk_times_of(ends, times, offsets):
    """The receive time of the chunk holding each byte position in `ends`."""
    return times[np.searchsorted(offsets, ends, side="right") - 1]


def test_stim300_sample_times_from_chunks(raw_sim):
    # A sample's time is the receive time of the chunk holding its datagram's last byte, from
    # the recording's own index (docs/sensors.md, "Recordings"). The simulated recording has no
    # corrupt datagrams, so datagram i ends at byte 38 (i + 1) - 1 (0x93: 38 bytes).
    from test_simulate import read_index
    rec = raw_sim / "recording"
    times, offsets = read_index(rec / "stim300.bin.idx")
    data = (rec / "stim300.bin").read_bytes()
    d = asvnav.decode_stim300(data, chunk_t_ns=times, chunk_offset=offsets)
    n = d["stats"]["frames_accepted"]
    assert n * 38 == len(data)
    np.testing.assert_array_equal(d["t_ns"], chunk_times_of(38 * np.arange(1, n + 1) - 1, times,
                                                            offsets))
    # The same samples as one chunk, then at t = 0.
    one = asvnav.decode_stim300(data)
    np.testing.assert_array_equal(one["gyro"], d["gyro"])
    assert not one["t_ns"].any()


def test_nmea_record_times_from_chunks(raw_sim):
    from test_simulate import read_index
    rec = raw_sim / "recording"
    times, offsets = read_index(rec / "gnss.nmea.idx")
    data = (rec / "gnss.nmea").read_bytes()
    d = asvnav.decode_nmea(data, chunk_t_ns=times, chunk_offset=offsets)
    ends = np.flatnonzero(np.frombuffer(data, dtype=np.uint8) == ord("\n"))
    assert len(d["records"]) == len(ends) > 100
    np.testing.assert_array_equal(d["t_ns"], chunk_times_of(ends, times, offsets))
    assert d["records"] == asvnav.decode_nmea(data)["records"]


@pytest.mark.parametrize("t, off, msg", [
    ([0, 1], None, "go together"),
    ([0, 1], [0], "one length"),
    ([0, 1], [1, 2], "start at byte 0"),
    ([0, 1, 2], [0, 20, 10], "increase"),
    ([0, 1], [0, 500], "increase"),
])
def test_bad_chunks(t, off, msg):
    data = b"$GPGGA,1*00\r\n" * 10
    kw = {"chunk_t_ns": np.array(t)}
    if off is not None:
        kw["chunk_offset"] = np.array(off)
    for f in (asvnav.decode_nmea, asvnav.decode_stim300):
        with pytest.raises(ValueError, match=msg):
            f(data, **kw)
