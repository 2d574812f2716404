#!/usr/bin/python3
"""Figures of `asvnav montecarlo` (thesis fig. 5.4-5.9, THU over time, NEES, NIS, residual ACF).

Usage: /usr/bin/python3 python/plot_montecarlo.py OUT_DIR [--check-layout]
Reads OUT_DIR/figures.json and the CSV files it names; writes OUT_DIR/figures/<name>.png.
With --check-layout it also checks every figure for overlapping text and for legends or labels
inside a plotting area (figure_layout.py), lists what it finds and exits 1 if anything.
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from figure_layout import layout_problems  # noqa: E402

CHECK_LAYOUT = False
PROBLEMS = []  # (figure, problem) found with --check-layout

UNIT_LABEL = {"m": "m", "deg": "deg", "m/s": "m/s", "deg/s": "deg/s", "m/s^2": "m/s$^2$",
              "deg/s^2": "deg/s$^2$", "deg/h": "deg/h", "mg": "mg"}


def load(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    return d


def envelope(ax, t, mean, std, pred, label_unit, name, estimator):
    ok = np.isfinite(mean)
    ax.fill_between(t[ok], (mean - 3 * std)[ok], (mean + 3 * std)[ok], color="tab:blue", alpha=0.15,
                    label="mean $\\pm 3\\sigma$ (runs)")
    ax.fill_between(t[ok], (mean - std)[ok], (mean + std)[ok], color="tab:blue", alpha=0.35,
                    label="mean $\\pm 1\\sigma$ (runs)")
    ax.plot(t[ok], mean[ok], color="tab:blue", lw=1.0, label="mean error")
    if np.isfinite(pred).any():
        ax.plot(t, 3 * pred, color="tab:red", lw=0.8, ls="--",
                label=f"$\\pm 3\\sigma$ {estimator}")
        ax.plot(t, -3 * pred, color="tab:red", lw=0.8, ls="--")
    ax.set_ylabel(f"{name} error [{UNIT_LABEL.get(label_unit, label_unit)}]")
    ax.grid(True, alpha=0.3)


def legend_above(ax, ncol):
    """The legend in a row above the axes, outside the data, from its left end."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.02), ncol=ncol, fontsize=8, borderaxespad=0)


def save(fig, out):
    fig.savefig(out, dpi=120)
    if CHECK_LAYOUT:
        PROBLEMS.extend((out.name, p) for p in layout_problems(fig))
    plt.close(fig)


def fig_envelope(out, f, d):
    chans = f["channels"]
    fig, axes = plt.subplots(len(chans), 1, figsize=(8, 0.6 + 2.4 * len(chans)), sharex=True,
                             layout="constrained")
    t = d["t_s"]
    for ax, c in zip(np.atleast_1d(axes), chans):
        p, s = c["prefix"], c["suffix"]
        envelope(ax, t, d[f"{p}_mean_{s}"], d[f"{p}_std_{s}"], d[f"{p}_pred_sigma_{s}"], c["unit"],
                 c["name"], f.get("estimator", "EKF"))
        # Scale to the 3 sigma envelope after the first seconds so the transient does not hide it.
        late = t > min(10.0, t[-1] / 4)
        lim = np.nanmax(np.abs(np.concatenate([
            (d[f"{p}_mean_{s}"] + 3 * d[f"{p}_std_{s}"])[late],
            (d[f"{p}_mean_{s}"] - 3 * d[f"{p}_std_{s}"])[late],
            3 * d[f"{p}_pred_sigma_{s}"][late]])))
        if np.isfinite(lim) and lim > 0:
            ax.set_ylim(-1.3 * lim, 1.3 * lim)
    axes = np.atleast_1d(axes)
    legend_above(axes[0], ncol=4)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f["title"])
    save(fig, out)


# Colours of the estimators; the full estimators after the EKF take the further ones in turn.
COLORS = {"ekf": "tab:blue", "complementary": "tab:green", "raw": "tab:gray"}
MORE_COLORS = ["tab:orange", "tab:purple", "tab:brown", "tab:olive"]


def estimator_colors(f):
    """The manifest's full estimators (the EKF alone in manifests without the list), coloured."""
    names = f.get("estimators", ["ekf"])
    more = iter(MORE_COLORS)
    return {n: COLORS.get(n) or next(more) for n in names}


def fig_comparison(out, f, d):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7.8), sharex=True, layout="constrained")
    t = d["t_s"]
    full = estimator_colors(f)
    colors = {**COLORS, **full}
    for ax, n in zip(axes, ["roll", "pitch", "yaw"]):
        for est in ["raw", "complementary", *reversed(list(full))]:
            m, s = d[f"{est}_{n}_mean_deg"], d[f"{est}_{n}_std_deg"]
            ax.fill_between(t, m - s, m + s, color=colors[est], alpha=0.3,
                            label=f"{est}: mean $\\pm 1\\sigma$")
        ax.set_ylabel(f"{n} error [deg]")
        ax.grid(True, alpha=0.3)
    legend_above(axes[0], ncol=3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f["title"])
    save(fig, out)


def fig_thu(out, f, d):
    fig, ax = plt.subplots(figsize=(8, 5.2), layout="constrained")
    t = d["t_s"]
    ax.semilogy(t, d["raw_thu95_m"], color="tab:gray", label="raw sensors (empirical p95)")
    ax.semilogy(t, d["complementary_thu95_m"], color="tab:green",
                label="complementary + raw GNSS (empirical p95)")
    full = estimator_colors(f)
    for est, color in full.items():
        ax.semilogy(t, d[f"{est}_thu95_m"], color=color, label=f"{est.upper()} (empirical p95)")
    for est, color in full.items():
        ax.semilogy(t, d[f"{est}_covariance_thu95_m"], color="tab:red" if est == "ekf" else color,
                    ls="--", label=f"{est.upper()} from its covariance (95 %)")
    ax.axhline(d["limit_m"][0], color="k", lw=1, ls=":", label="requirement B (1 m)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("THU95 [m]")
    ax.grid(True, which="both", alpha=0.3)
    legend_above(ax, ncol=2)
    fig.suptitle(f["title"])
    save(fig, out)


def fig_consistency(out, f, d):
    series = f["series"]
    fig, axes = plt.subplots(len(series), 1, figsize=(8, 0.6 + 2.4 * len(series)), sharex=True,
                             layout="constrained")
    t = d["t_s"]
    for ax, s in zip(np.atleast_1d(axes), series):
        n = s["name"]
        m = d[f"{n}_mean"]
        ok = np.isfinite(m)
        ax.plot(t[ok], m[ok], lw=0.8, color="tab:blue", label="average over runs")
        ax.plot(t[ok], d[f"{n}_lo"][ok], color="tab:red", lw=0.8, ls="--", label="95 % bounds")
        ax.plot(t[ok], d[f"{n}_hi"][ok], color="tab:red", lw=0.8, ls="--")
        ax.axhline(s["dim"], color="k", lw=0.6, ls=":", label="dimension (expected value)")
        ax.set_ylabel(f"{n.replace('_', ' ')} [-]\n(dim {s['dim']})")
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        frac = s.get("fraction_inside")
        if frac is not None:
            ax.set_title(f"inside the bounds at {100 * frac:.1f} % of epochs", fontsize=8,
                         loc="right")
    axes = np.atleast_1d(axes)
    # Two columns: a row of three reaches the fraction at the right end when it reads 100.0 %.
    legend_above(axes[0], ncol=2)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f["title"])
    save(fig, out)


def fig_acf(out, f, d):
    names = [n for n in d.dtype.names if n.endswith("_acf")]
    fig, ax = plt.subplots(figsize=(10, 4.5), layout="constrained")
    lag = d["lag"]
    for n in names:
        ax.plot(lag[1:], d[n][1:], lw=0.8, label=n[:-4])
    b = d["bound"][0]
    ax.axhline(b, color="k", ls="--", lw=0.8, label="95 % bound")
    ax.axhline(-b, color="k", ls="--", lw=0.8)
    ax.set_xlabel("lag [samples]")
    ax.set_ylabel("autocorrelation [-]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax.set_title(f["title"])
    save(fig, out)


def fig_sweep(out, f, d):
    """THU95, the attitude p95 and the NEES fraction against the swept key's value."""
    v = np.atleast_1d(d["value"])
    fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    axes[0].plot(v, np.atleast_1d(d["ekf_thu95_m"]), "o-", label="EKF THU95")
    axes[0].set_ylabel("THU95 [m]")
    for name, label in (("roll", "roll"), ("pitch", "pitch"), ("heading", "heading")):
        axes[1].plot(v, np.atleast_1d(d[f"ekf_{name}_error_p95_deg"]), "o-", label=label)
    axes[1].set_ylabel("error p95 [deg]")
    axes[2].plot(v, np.atleast_1d(d["nees_fraction_inside"]), "o-", label="smallest block")
    axes[2].axhline(0.95, color="k", ls="--", lw=0.8, label="95 %")
    axes[2].set_ylabel("NEES inside [-]")
    axes[2].set_xlabel(f["key"])
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    axes[0].set_title(f["title"], fontsize=9)
    fig.tight_layout()
    save(fig, out)


def main():
    global CHECK_LAYOUT
    args = [a for a in sys.argv[1:] if a != "--check-layout"]
    CHECK_LAYOUT = len(args) < len(sys.argv) - 1
    if len(args) != 1:
        sys.exit("usage: plot_montecarlo.py OUT_DIR [--check-layout]")
    root = pathlib.Path(args[0])
    manifest = json.loads((root / "figures.json").read_text())
    (root / "figures").mkdir(exist_ok=True)
    kinds = {"envelope": fig_envelope, "comparison": fig_comparison, "thu": fig_thu,
             "consistency": fig_consistency, "acf": fig_acf, "sweep": fig_sweep}
    for f in manifest:
        d = load(root / f["csv"])
        kinds[f["kind"]](root / "figures" / (f["name"] + ".png"), f, d)
    print(f"{len(manifest)} figures in {root / 'figures'}")
    if CHECK_LAYOUT:
        for name, p in PROBLEMS:
            print(f"layout: {name}: {p}")
        if PROBLEMS:
            sys.exit(1)
        print(f"layout: {len(manifest)} figures checked, no overlapping text")


if __name__ == "__main__":
    main()
