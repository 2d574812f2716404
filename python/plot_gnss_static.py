#!/usr/bin/python3
"""Figures for `asvnav gnss-static` (thesis app. F, fig. F.2-F.4): the horizontal scatter of the
fixes about their mean, the north/east/up deviations and the heading deviation against time, and
their histograms with the fitted normal. Usage: plot_gnss_static.py OUTDIR FIGDIR (reads
deviations.csv, heading.csv if present, histograms.csv)."""
import csv, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def columns(path):
    out = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            for k, v in r.items():
                out.setdefault(k, []).append(float(v) if v not in ("", None) else float("nan"))
    return out


def main():
    outdir, figdir = sys.argv[1:3]
    os.makedirs(figdir, exist_ok=True)
    dev = columns(os.path.join(outdir, "deviations.csv"))
    hpath = os.path.join(outdir, "heading.csv")
    head = columns(hpath) if os.path.exists(hpath) else None

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(dev["east_m"], dev["north_m"], "C0.", ms=2)
    ax.plot([0], [0], "C3+", ms=12, label="mean")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("fixes about their mean")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "gnss_static_scatter.png"), dpi=120)
    plt.close(fig)

    rows = 4 if head else 3
    fig, axs = plt.subplots(rows, 1, figsize=(10, 2.2 * rows), sharex=True)
    t = dev["t_s"]
    x = t if all(v == v for v in t) else list(range(len(t)))
    for a, key in zip(axs, ["north_m", "east_m", "up_m"]):
        a.plot(x, dev[key], "C0-", lw=0.6)
        a.set_ylabel(key.replace("_m", " [m]"))
    if head:
        th = head["t_s"]
        xh = th if all(v == v for v in th) else list(range(len(th)))
        axs[3].plot(xh, head["deviation_deg"], "C1-", lw=0.6)
        axs[3].set_ylabel("heading dev. [deg]")
    axs[-1].set_xlabel("time since start of log [s]" if x is t else "sample")
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "gnss_static_timeseries.png"), dpi=120)
    plt.close(fig)

    hist = {}
    with open(os.path.join(outdir, "histograms.csv")) as f:
        for r in csv.DictReader(f):
            hist.setdefault(r["series"], []).append(r)
    fig, axs = plt.subplots(1, len(hist), figsize=(4 * len(hist), 3.6))
    if len(hist) == 1:
        axs = [axs]
    for a, (name, h) in zip(axs, hist.items()):
        lo = [float(r["bin_lo"]) for r in h]
        hi = [float(r["bin_hi"]) for r in h]
        a.bar(lo, [float(r["count"]) for r in h], width=[b - c for c, b in zip(lo, hi)],
              align="edge", color="C0", alpha=0.6, label="samples")
        a.plot([(c + b) / 2 for c, b in zip(lo, hi)], [float(r["normal_count"]) for r in h],
               "C3-", label="normal fit")
        unit = name.rsplit("_", 1)[-1]
        a.set_xlabel(f"{name.rsplit('_', 1)[0].replace('_', ' ')} [{unit}]")
        a.set_title(name)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "gnss_static_histograms.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
