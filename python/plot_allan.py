#!/usr/bin/python3
"""Allan deviation figures for `asvnav allan`: one log-log plot per channel with the
overlapping ADEV and its confidence band, the non-overlapping ADEV, and the fitted IEEE 952
slope lines (-1 quantisation, -1/2 random walk, 0 bias instability, +1/2 rate random walk).
Usage: plot_allan.py allan.csv summary.json FIGDIR"""
import csv, json, math, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    csv_path, summary_path, figdir = sys.argv[1:4]
    os.makedirs(figdir, exist_ok=True)
    rows = {}
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["channel"], []).append(r)
    summary = json.load(open(summary_path))
    for ch, rs in rows.items():
        tau = [float(r["tau_s"]) for r in rs]
        oadev = [float(r["oadev"]) for r in rs]
        adev = [float(r["adev"]) for r in rs]
        lo = [float(r["oadev_lo"]) for r in rs]
        hi = [float(r["oadev_hi"]) for r in rs]
        info = summary["channels"].get(ch, {})
        unit = info.get("unit", "")
        c = info.get("coefficients", {})
        fig, ax = plt.subplots(figsize=(9.5, 5), layout="constrained")
        ax.fill_between(tau, lo, hi, color="C0", alpha=0.25, label="OADEV confidence interval")
        ax.loglog(tau, oadev, "C0.-", label="overlapping ADEV")
        ax.loglog(tau, adev, "C1x", ms=4, label="ADEV (non-overlapping)")
        t0, t1 = min(tau), max(tau)
        grid = [t0 * (t1 / t0) ** (i / 50) for i in range(51)] if t1 > t0 else [t0]
        if c.get("quantization"):
            q = c["quantization"]
            ax.loglog(grid, [math.sqrt(3) * q / t for t in grid], "C2--", lw=1,
                      label=f"Q = {q:.3g} (slope -1)")
        if c.get("random_walk"):
            n = c["random_walk"]
            ax.loglog(grid, [n / math.sqrt(t) for t in grid], "C3--", lw=1,
                      label=f"N = {n:.3g} at 1 s (slope -1/2)")
        if c.get("bias_instability_min"):
            b = c["bias_instability_min"]
            ax.loglog(grid, [b] * len(grid), "C4:", lw=1,
                      label=f"minimum {b:.3g} at {c.get('bias_instability_tau_s', 0):.3g} s")
        if c.get("rate_random_walk"):
            k = c["rate_random_walk"]
            ax.loglog(grid, [k * math.sqrt(t / 3) for t in grid], "C5--", lw=1,
                      label=f"K = {k:.3g} at 3 s (slope +1/2)")
        ax.set_xlabel("tau [s]")
        ax.set_ylabel(f"Allan deviation [{unit}]")
        ax.set_title(f"Allan deviation: {ch}")
        ax.grid(True, which="both", alpha=0.3)
        # Beside the axes: the fitted lines cross every part of the plot.
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
        lo_y = min(v for v in lo + adev if v > 0)
        hi_y = max(hi + adev)
        ax.set_ylim(lo_y / 2, hi_y * 2)
        fig.savefig(os.path.join(figdir, f"allan_{ch}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
