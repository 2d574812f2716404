"""The ROS tests' input: 30 s of the reference scenario (config/scenarios/reference-calm.yaml)
simulated with its raw byte streams, `asvnav simulate --raw` (docs/cli.md)."""
import os
import subprocess

import yaml


def simulate(asvnav, src, tmp, duration_s=30.0):
    """Simulates into tmp/sim; returns that folder (the recording is its `recording`)."""
    scenario = os.path.join(tmp, "scenario.yaml")
    with open(os.path.join(src, "config/scenarios/reference-calm.yaml")) as f:
        s = yaml.safe_load(f)
    s["duration_s"] = duration_s
    with open(scenario, "w") as f:
        yaml.safe_dump(s, f)
    out = os.path.join(tmp, "sim")
    subprocess.run([asvnav, "simulate", "--scenario", scenario, "--out", out, "--raw"],
                   check=True, stdout=subprocess.DEVNULL, timeout=60)
    return out
