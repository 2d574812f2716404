#!/usr/bin/python3
"""Simulates a scenario's truth (asvnav.simulate: the full 6-DOF model, RK4) and plots the
track and the roll, pitch and speed.

Usage: simulate_plot.py SCENARIO.yaml OUT_DIR [SEED]"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import asvnav


def main():
    scenario, out_dir = sys.argv[1:3]
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else None
    t = asvnav.simulate(scenario, seed=seed)
    eta, nu = t["eta"], t["nu"]
    os.makedirs(out_dir, exist_ok=True)
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5), layout="constrained")
    a.plot(eta[:, 1], eta[:, 0])
    a.set_xlabel("east [m]")
    a.set_ylabel("north [m]")
    a.set_aspect("equal", adjustable="datalim")
    a.set_title(f"{t['scenario']}: track")
    b.plot(t["t"], np.degrees(eta[:, 3]), label="roll [deg]")
    b.plot(t["t"], np.degrees(eta[:, 4]), label="pitch [deg]")
    b.plot(t["t"], np.linalg.norm(nu[:, :3], axis=1), label="speed [m/s]")
    b.set_xlabel("t [s]")
    b.legend()
    path = os.path.join(out_dir, "truth.png")
    fig.savefig(path, dpi=80)
    print(f"{len(t['t'])} samples, final position {eta[-1, :2].round(3)} m -> {path}")


if __name__ == "__main__":
    main()
