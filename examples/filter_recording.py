#!/usr/bin/python3
"""Filters a recording stepwise with the strapdown INS (or the EKF) from Python: the
recording's measurements as asvnav filter decodes them (asvnav.recording_measurements), each
handed to the estimator in the pipeline's order, and the estimate of every epoch; plots the
roll, pitch and heading with their 3-sigma bands.

Usage: filter_recording.py RECORDING OUT_DIR [ins|ekf]
(a recording: asvnav simulate --scenario FILE --raw --out DIR makes DIR/recording)."""
import os
import sys

import numpy as np

import asvnav


def run_estimator(est, meas):
    """Feeds the measurements of asvnav.recording_measurements to est (asvnav.Ins or
    asvnav.Ekf) in their order, as the pipeline does: per IMU epoch the IMU sample, then its
    inclinometer sample. Returns the estimates (dicts) of the epochs after initialisation."""
    imu, incl, gnss, thr = meas["imu"], meas["inclinometer"], meas["gnss"], meas["thruster"]
    i = g = k = 0
    out = []
    for kind in meas["order"]:
        if kind == 0:
            est.process_imu(int(imu["t_ns"][i]), imu["gyro"][i], imu["accel"][i])
            est.process_inclinometer(int(incl["t_ns"][i]), incl["roll_rad"][i],
                                     incl["pitch_rad"][i])
            i += 1
            if est.initialised:
                out.append(est.estimate())
        elif kind == 1:
            p = gnss["p_n"][g]
            h = gnss["heading_rad"][g]
            v = gnss["v_n"][g]
            est.process_gnss(int(gnss["t_ns"][g]), gnss["quality"][g],
                             p_n=None if np.isnan(p).any() else p,
                             heading_rad=None if np.isnan(h) else float(h),
                             v_n=None if np.isnan(v).any() else v,
                             sigma_north_m=gnss["sigma_north_m"][g],
                             sigma_east_m=gnss["sigma_east_m"][g],
                             sigma_down_m=gnss["sigma_down_m"][g],
                             sigma_heading_rad=gnss["sigma_heading_rad"][g],
                             sigma_velocity_m_s=gnss["sigma_velocity_m_s"][g])
            g += 1
        else:
            est.process_thruster(int(thr["t_ns"][k]), thr["f_N"][k], thr["alpha_rad"][k])
            k += 1
    return out


def main():
    recording, out_dir = sys.argv[1:3]
    kind = sys.argv[3] if len(sys.argv) > 3 else "ins"
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    est = asvnav.Ins() if kind == "ins" else asvnav.Ekf()
    e = run_estimator(est, asvnav.recording_measurements(recording))
    t = np.array([x["t_ns"] for x in e]) * 1e-9
    eta = np.array([x["eta"] for x in e])
    sig = np.array([x["sigma"][:6] for x in e])
    os.makedirs(out_dir, exist_ok=True)
    fig, axs = plt.subplots(3, 1, figsize=(8, 7), sharex=True, layout="constrained")
    for ax, j, name in zip(axs, (3, 4, 5), ("roll", "pitch", "heading")):
        ax.plot(t, np.degrees(eta[:, j]), label=name)
        ax.fill_between(t, np.degrees(eta[:, j] - 3 * sig[:, j]),
                        np.degrees(eta[:, j] + 3 * sig[:, j]), alpha=0.3, label="3 sigma")
        ax.set_ylabel(name + " [deg]")
        ax.legend(loc="upper right")
    axs[-1].set_xlabel("t [s]")
    fig.suptitle(f"asvnav.{type(est).__name__} on {os.path.basename(os.path.abspath(recording))}")
    path = os.path.join(out_dir, "attitude.png")
    fig.savefig(path, dpi=80)
    print(f"{len(e)} epochs, final position {eta[-1, :3].round(3)} m -> {path}")


if __name__ == "__main__":
    main()
