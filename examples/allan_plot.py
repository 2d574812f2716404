#!/usr/bin/python3
"""Allan deviation of a rate series (asvnav.allan_deviation) with its confidence band, the
non-overlapped deviation and the IEEE 952 random-walk coefficient, on a log-log plot.

Usage: allan_plot.py DATA.txt TAU0_S OUT_DIR [--phase]
(DATA.txt: one number a line, '#' comments; --phase: the numbers are phase, e.g. an angle)."""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import asvnav


def main():
    path, tau0, out_dir = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    y = np.loadtxt(path, comments="#")
    a = asvnav.allan_deviation(y, tau0_s=tau0, phase="--phase" in sys.argv[4:])
    os.makedirs(out_dir, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    ax.fill_between(a["tau_s"], a["oadev_lo"], a["oadev_hi"], alpha=0.3, label="1 sigma")
    ax.loglog(a["tau_s"], a["oadev"], "o-", label="overlapped")
    ax.loglog(a["tau_s"], a["adev"], "x--", label="non-overlapped")
    n = a["coefficients"]["random_walk"]
    if n is not None:
        ax.loglog(a["tau_s"], n / np.sqrt(a["tau_s"]), ":", label=f"N = {n:.3g} (slope -1/2)")
    ax.set_xlabel("tau [s]")
    ax.set_ylabel("Allan deviation")
    ax.legend()
    ax.set_title(os.path.basename(path))
    out = os.path.join(out_dir, "allan.png")
    fig.savefig(out, dpi=80)
    print(f"{len(a['tau_s'])} averaging times, minimum {a['oadev'].min():.4g} -> {out}")


if __name__ == "__main__":
    main()
