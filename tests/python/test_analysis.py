"""The Allan deviation against the direct numpy formulas on the Stable32 PHASE.DAT and the NBS14
1000-point set (tests/data/allan/README.md), and against Stable32's own results; the whiteness
tests against their definitions computed in numpy."""
import math
import os

import numpy as np
import pytest

import asvnav
from conftest import DATA

ALLAN = os.path.join(DATA, "allan")
# The O(N) running-sum evaluation and the direct sums below add the same terms in another
# order: their difference is rounding, about n eps = 2e-13 for n = 10^3 terms, amplified by the
# cancellation in the differences of averages (the data's magnitude over the smallest
# deviation: below 200 for both sets): below 4e-11 relative, inside RTOL.
RTOL = 1e-10


def phase_dat():
    return np.loadtxt(os.path.join(ALLAN, "PHASE.DAT"), comments="#")


def nbs14_1000():
    n = [1234567890]
    for _ in range(999):
        n.append((16807 * n[-1]) % 2147483647)
    return np.array(n[:1000], dtype=float) / 2147483647


def avar_direct(y, m):
    """Non-overlapped Allan variance: half the mean squared difference of consecutive
    averages of m samples (NIST SP 1065 eq. 6)."""
    k = len(y) // m
    ybar = y[: k * m].reshape(k, m).mean(axis=1)
    return 0.5 * np.mean(np.diff(ybar) ** 2)


def oavar_direct(y, m, tau0=1.0):
    """Overlapped Allan variance from the phase x (NIST SP 1065 eq. 11)."""
    x = np.concatenate([[0.0], np.cumsum(y) * tau0])
    d = x[2 * m:] - 2 * x[m:-m] + x[: -2 * m]
    return np.sum(d ** 2) / (2 * (m * tau0) ** 2 * (len(x) - 2 * m))


@pytest.mark.parametrize("data", ["phase", "nbs14"])
def test_allan_against_numpy(data):
    if data == "phase":
        d = asvnav.allan_deviation(phase_dat(), tau0_s=1.0, spacing="all", phase=True)
        y = np.diff(phase_dat())
    else:
        y = nbs14_1000()
        d = asvnav.allan_deviation(y, tau0_s=1.0, spacing="all")
    assert list(d["m"]) == list(range(1, len(y) // 4 + 1))
    for i, m in enumerate(d["m"]):
        assert d["adev"][i] == pytest.approx(math.sqrt(avar_direct(y, m)), rel=RTOL)
        assert d["oadev"][i] == pytest.approx(math.sqrt(oavar_direct(y, m)), rel=RTOL)
        assert d["n"][i] == len(y) + 1 - 2 * m and d["n_adev"][i] == len(y) // m - 1
        assert d["oadev_lo"][i] < d["oadev"][i] < d["oadev_hi"][i]
    np.testing.assert_array_equal(d["tau_s"], d["m"] * 1.0)


def test_allan_against_stable32():
    # Stable32 1.60's overlapped deviations, printed to 5 digits: agreement to their rounding.
    rows = np.loadtxt(os.path.join(ALLAN, "phase_dat_oadev_octave.txt"), comments="#")
    d = asvnav.allan_deviation(phase_dat(), phase=True)
    np.testing.assert_array_equal(d["m"], rows[:, 0])
    np.testing.assert_allclose(d["oadev"], rows[:, 5], rtol=5e-5)


def test_allan_tau0_scales_tau():
    y = nbs14_1000()
    a = asvnav.allan_deviation(y, tau0_s=0.005, factors=[1, 10, 100])
    np.testing.assert_array_equal(a["tau_s"], [0.005, 0.05, 0.5])
    # NIST SP 1065 pp. 107-108: ADEV 2.922319e-01, 9.965736e-02, 3.897804e-02 (7 digits).
    np.testing.assert_allclose(a["adev"], [2.922319e-01, 9.965736e-02, 3.897804e-02], rtol=2e-7)
    np.testing.assert_allclose(a["oadev"], [2.922319e-01, 9.159953e-02, 3.241343e-02], rtol=2e-7)
    assert set(a["coefficients"]) >= {"random_walk", "bias_instability_min", "quantization"}


def chi2_sf_even(q, df):
    """P(X > q) for X ~ chi2(df), df even: exp(-q/2) sum_{k < df/2} (q/2)^k / k!."""
    return math.exp(-q / 2) * sum((q / 2) ** k / math.factorial(k) for k in range(df // 2))


def test_whiteness_against_numpy():
    rng = np.random.default_rng(5)
    x = rng.standard_normal(2000) + 0.3
    # Sums of 2000 terms in another order: rounding near 1e-13 relative. The skewness (about
    # 0.05) and the Jarque-Bera statistic lose the mean's cancellation on top (a factor of
    # 20); a p-value's relative error is its statistic's times d ln p / d ln q (below 20 here).
    w = asvnav.whiteness(x, lags=[10, 20], acf_lags=30)
    xc = x - x.mean()
    r = np.array([np.dot(xc[:-k], xc[k:]) for k in range(1, 31)]) / np.dot(xc, xc)
    np.testing.assert_allclose(w["acf"], r, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(asvnav.autocorrelation(x, 30), r, rtol=1e-12, atol=1e-15)
    n = len(x)
    assert w["acf_bound"] == pytest.approx(1.959963984540054 / math.sqrt(n), rel=1e-14)
    for res, h in zip(w["ljung_box"], (10, 20)):
        q = n * (n + 2) * np.sum(r[:h] ** 2 / (n - np.arange(1, h + 1)))
        assert res["lag"] == h and res["df"] == h
        assert res["q"] == pytest.approx(q, rel=1e-12)
        assert res["p"] == pytest.approx(chi2_sf_even(q, h), rel=1e-9)
    for res, h in zip(w["box_pierce"], (10, 20)):
        assert res["q"] == pytest.approx(n * np.sum(r[:h] ** 2), rel=1e-12)
    m2 = np.mean(xc ** 2)
    mo = w["moments"]
    assert mo["mean"] == pytest.approx(x.mean(), rel=1e-13)
    assert mo["variance"] == pytest.approx(np.var(x, ddof=1), rel=1e-12)
    s, k = np.mean(xc ** 3) / m2 ** 1.5, np.mean(xc ** 4) / m2 ** 2
    assert mo["skewness"] == pytest.approx(s, rel=1e-9)
    assert mo["kurtosis"] == pytest.approx(k, rel=1e-12)
    jb = n / 6 * (s ** 2 + (k - 3) ** 2 / 4)
    assert w["jarque_bera"]["statistic"] == pytest.approx(jb, rel=1e-9)
    assert w["jarque_bera"]["p"] == pytest.approx(math.exp(-jb / 2), rel=1e-9)  # chi2(2)
    out = np.mean(np.abs(r) > w["acf_bound"])
    assert w["acf_outside_fraction"] == pytest.approx(out, abs=1e-15)


def test_block_average_and_decimate():
    x = np.arange(10.0)
    np.testing.assert_array_equal(asvnav.block_average(x, 3), [1.0, 4.0, 7.0])
    np.testing.assert_array_equal(asvnav.decimate(x, 4), [0.0, 4.0, 8.0])
