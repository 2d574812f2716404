#!/usr/bin/python3
"""asvnav_ros end to end (docs/ros.md, "Tests"): a simulated recording played through `file:`
devices into the node, with a roscore of its own on the loopback address, and a rospy subscriber
that checks the rates, frames and covariances of what it publishes, and its estimates against
the simulation's truth. Also: no master, and bad parameters, each give one message and an exit.

The node runs under roslaunch with ros/launch/asvnav.launch (the thesis's topics /imu_data and
/gps_data) from the build tree's ROS package. Usage: node_test.py ASVNAV_BIN ASVNAV_ROS_BIN
SOURCE_DIR ROS_PACKAGE_DIR. Every process it starts runs in a
session of its own and is ended, with its children, when the test ends, passes or fails."""
import csv
import json
import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

import numpy
import yaml

import reference_recording

ASVNAV, NODE, SRC, PACKAGE = sys.argv[1:5]
TMP = tempfile.mkdtemp(prefix="asvnav_ros_test_")
DURATION_S = 28.0  # the node's run over the 30 s recording
FUSION_PLAY_S = 10  # of the bag played into the fusion mode
START_UTC = 1780308000.0  # mb-two.yaml's emulator start_utc, 2026-06-01T10:00:00Z
PROCS = []
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ros_env(port):
    env = dict(os.environ)
    env.update(ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1",
               ROS_HOME=os.path.join(TMP, "ros"), ROS_LOG_DIR=os.path.join(TMP, "log"))
    env.pop("ROS_HOSTNAME", None)
    return env


def start(args, env, log):
    p = subprocess.Popen(args, env=env, stdout=open(os.path.join(TMP, log), "w"),
                         stderr=subprocess.STDOUT, start_new_session=True)
    PROCS.append(p)
    return p


def stop_all():
    for p in reversed(PROCS):
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
    end = time.time() + 5
    for p in PROCS:
        try:
            p.wait(max(0.1, end - time.time()))
        except subprocess.TimeoutExpired:
            pass
        try:
            os.killpg(p.pid, signal.SIGKILL)  # the children of roscore too
        except ProcessLookupError:
            pass
        if p.poll() is None:
            p.wait()


def log_of(name):
    with open(os.path.join(TMP, name)) as f:
        return f.read()


def run_node(env, args, log, timeout):
    """The node's exit status and its output, or None when it did not exit within timeout."""
    p = start([NODE] + args, env, log)
    try:
        return p.wait(timeout), log_of(log)
    except subprocess.TimeoutExpired:
        return None, log_of(log)


# Geodesy for the truth: WGS84 geodetic -> ECEF -> NED about a point (what GeographicLib's
# LocalCartesian, behind geo::LocalNed, computes).
A, F = 6378137.0, 1 / 298.257223563
E2 = F * (2 - F)


def ecef(lat, lon, h):
    la, lo = math.radians(lat), math.radians(lon)
    n = A / math.sqrt(1 - E2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1 - E2) + h) * math.sin(la))


def ned_axes(lat, lon):
    la, lo = math.radians(lat), math.radians(lon)
    north = (-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la))
    east = (-math.sin(lo), math.cos(lo), 0.0)
    down = (-math.cos(la) * math.cos(lo), -math.cos(la) * math.sin(lo), -math.sin(la))
    return north, east, down


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def truth_in_map(origin_sim, origin_map, ned):
    """A NED point about the simulation's origin as NED about the map frame's origin."""
    o_s, o_m = ecef(*origin_sim), ecef(*origin_map)
    ax_s, ax_m = ned_axes(*origin_sim[:2]), ned_axes(*origin_map[:2])
    x = [o_s[i] + sum(ned[k] * ax_s[k][i] for k in range(3)) - o_m[i] for i in range(3)]
    return [dot(x, ax_m[k]) for k in range(3)]


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def euler_zyx(q):
    x, y, z, w = q.x, q.y, q.z, q.w
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def chunks_of(recording, name):
    """A recorded device's chunks: its bytes cut at the offsets of its index (io/recording.h)."""
    with open(os.path.join(recording, name), "rb") as f:
        data = f.read()
    with open(os.path.join(recording, name + ".idx"), "rb") as f:
        idx = f.read()[8:]
    offsets = [struct.unpack_from("<Q", idx, i)[0] for i in range(0, len(idx), 16)] + [len(data)]
    return [data[offsets[k]:offsets[k + 1]] for k in range(len(offsets) - 1)]


def rate_hz(stamps):
    return (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 else 0.0


def simulate():
    return reference_recording.simulate(ASVNAV, SRC, TMP)


def main():
    sim = simulate()
    rec = os.path.join(sim, "recording")
    port = free_port()
    env = ros_env(port)
    config = os.path.join(SRC, "config/live/falcon360t.yaml")

    # No master: one message, exit 1, within the node's 5 s wait (and no hang).
    t0 = time.time()
    rc, out = run_node(env, ["_config:=" + config], "no_master.log", 20)
    check(rc == 1 and "no ROS master at http://127.0.0.1:%d" % port in out,
          "no master: exit 1 with one message (rc %s, %.1f s): %s" % (rc, time.time() - t0, out))

    roscore = start(["roscore", "-p", str(port)], env, "roscore.log")
    os.environ.update(env)
    import rosgraph
    master = rosgraph.Master("/node_test")
    end = time.time() + 15
    while True:
        try:
            master.getPid()
            break
        except Exception:
            if time.time() > end or roscore.poll() is not None:
                raise RuntimeError("roscore did not start: " + log_of("roscore.log"))
            time.sleep(0.1)

    # Bad parameters: one message naming the parameter, exit 2.
    # (Each run under a name of its own: the command line's private parameters stay on the master.)
    for k, (args, expect) in enumerate([([], "parameter ~config"),
                         (["_config:=" + config, "_confg:=x"], "unknown parameter ~confg"),
                         (["_config:=" + config, "_duration_s:=soon"], "~duration_s must be a number"),
                         (["_config:=/nonexistent/live.yaml"], "/nonexistent/live.yaml"),
                         (["_config:=" + config, "_estimator:=ukf"], "ukf"),
                         (["_config:=" + config, "_mode:=fuse"], "~mode must be devices or fusion"),
                         (["_config:=" + config, "_mode:=fusion", "_record_dir:=" + TMP],
                          "~record_dir is for ~mode devices"),
                         (["_config:=" + config, "_use_inclinometer:=false"],
                          "~use_inclinometer is for ~mode fusion")]):
        rc, out = run_node(env, args + ["__name:=asvnav_bad%d" % k], "bad%d.log" % k, 20)
        lines = [l for l in out.splitlines() if l.strip()]
        check(rc in (1, 2) and len(lines) == 1 and expect in lines[0],
              "bad parameters %s: one message and an exit (rc %s): %s" % (args, rc, out.strip()))

    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import PoseWithCovarianceStamped, TwistWithCovarianceStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, JointState, NavSatFix, TimeReference
    from tf2_msgs.msg import TFMessage

    rospy.init_node("node_test", anonymous=True, disable_signals=True)
    got = {}
    from geometry_msgs.msg import Vector3Stamped

    def keep(topic, cls):
        got[topic] = []
        rospy.Subscriber(topic, cls, lambda m: got[topic].append(m), queue_size=10000)

    for topic, cls in [("/imu_data", Imu), ("/gps_data", NavSatFix), ("/gnss/heading", Imu),
                       ("/gnss/vel", TwistWithCovarianceStamped),
                       ("/gnss/time_reference", TimeReference), ("/thruster/state", JointState),
                       ("/odometry", Odometry), ("/pose", PoseWithCovarianceStamped),
                       ("/tf", TFMessage), ("/tf_static", TFMessage),
                       ("/diagnostics", DiagnosticArray), ("/map_origin", NavSatFix),
                       ("/imu/inclinometer", Vector3Stamped)]:
        keep(topic, cls)
    # The raw bytes through rosbag's recorder (C++: 2000 chunks a second would load rospy).
    raw_bag = os.path.join(TMP, "raw.bag")
    recorder = start(["rosbag", "record", "-O", raw_bag, "/raw"], env, "record.log")
    time.sleep(0.5)  # the subscriptions registered
    devices = "{%s}" % ", ".join("%s: 'file:%s'" % (d, rec) for d in ("stim300", "gnss", "encoders"))
    launch = start(["roslaunch", "asvnav", "asvnav.launch", "config:=" + config,
                    "devices:=" + devices, "duration_s:=%g" % DURATION_S],
                   dict(env, ROS_PACKAGE_PATH=PACKAGE), "launch.log")
    try:
        rc = launch.wait(DURATION_S + 25)
    except subprocess.TimeoutExpired:
        rc = None
    out = log_of("launch.log")
    check(rc == 0 and "asvnav_ros: stopped after" in out,
          "the node ran under roslaunch and stopped (rc %s): %s" % (rc, out[-3000:]))
    time.sleep(1.0)  # the last messages in flight
    os.killpg(recorder.pid, signal.SIGINT)  # the recorder closes the bag on SIGINT
    try:
        recorder.wait(10)
    except subprocess.TimeoutExpired:
        pass
    # `rosbag record` is a wrapper: it can exit before its recorder has closed the bag, which is
    # written as raw.bag.active and renamed raw.bag when closed. Wait for that, 20 s at most.
    deadline = time.monotonic() + 20.0
    while (not os.path.exists(raw_bag) or os.path.exists(raw_bag + ".active")) and \
            time.monotonic() < deadline:
        time.sleep(0.1)
    n = {k: len(v) for k, v in got.items()}
    print("messages:", n, flush=True)

    # Rates and frames.
    imu = got["/imu_data"]
    stamps = [m.header.stamp.to_sec() for m in imu]
    check(abs(rate_hz(stamps) - 200.0) < 2.0, "/imu_data at 200 Hz: %.2f" % rate_hz(stamps))
    check(len(imu) > 0.9 * 200 * DURATION_S, "/imu_data: %d messages" % len(imu))
    check(all(m.header.frame_id == "imu_link" for m in imu), "/imu_data in imu_link")
    # Covariances from the sensor file: sigma = N sqrt(200 Hz), ARW 0.15 deg/sqrt(h), VRW 0.06
    # m/s/sqrt(h) (config/sensors/stim300.yaml).
    with open(os.path.join(SRC, "config/sensors/stim300.yaml")) as f:
        model = yaml.safe_load(f)["model"]
    sg = math.radians(model["gyro_arw_deg_per_sqrt_h"]) / 60 * math.sqrt(200)
    sa = model["accel_vrw_m_per_s_per_sqrt_h"] / 60 * math.sqrt(200)
    m0 = imu[len(imu) // 2]
    check(all(abs(m0.angular_velocity_covariance[i] - (sg * sg if i in (0, 4, 8) else 0)) < 1e-15
              for i in range(9)), "/imu_data gyro covariance %s" % (m0.angular_velocity_covariance,))
    check(all(abs(m0.linear_acceleration_covariance[i] - (sa * sa if i in (0, 4, 8) else 0)) < 1e-15
              for i in range(9)), "/imu_data accel covariance")
    check(m0.orientation_covariance[0] == -1.0, "/imu_data has no orientation")
    # Specific force in FLU: up, about g (the calm vessel rolls and pitches little).
    fz = sum(m.linear_acceleration.z for m in imu) / len(imu)
    check(abs(fz - 9.816) < 0.05, "/imu_data specific force up in FLU: %.3f m/s^2" % fz)

    incl = got["/imu/inclinometer"]
    check(len(incl) > 0.9 * 200 * DURATION_S and all(m.header.frame_id == "imu_link" for m in incl)
          and abs(sum(m.vector.z for m in incl) / len(incl) - 9.816) < 0.05,
          "imu/inclinometer: %d, specific force up in FLU" % len(incl))
    # The raw bytes, recorded from /raw and imported: each device's chunks are chunks of its
    # recorded file, byte for byte and in order, and at least 80 % of them (the recorder misses
    # the chunks before it connects, the node stops 2 s before the file's end, and a publisher
    # drops the oldest messages of a subscriber that falls behind by its queue, 2 s of chunks);
    # asvnav filter runs on the imported recording.
    imported = os.path.join(TMP, "imported")
    r = subprocess.run([ASVNAV, "import-bag", "--bag", raw_bag, "--out", imported],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, "import-bag of the recorded /raw: " + (r.stdout + r.stderr).strip())
    with open(os.path.join(rec, "manifest.json")) as f:
        recorded = json.load(f)["devices"]
    with open(os.path.join(imported, "manifest.json")) as f:
        got_devices = {d["name"]: d for d in json.load(f)["devices"]}
    for d in recorded:
        orig = chunks_of(rec, d["file"])
        g = got_devices.get(d["name"])
        got_chunks = chunks_of(imported, g["file"]) if g and g["protocol"] == d["protocol"] else []
        i = matched = 0
        for c in got_chunks:
            while i < len(orig) and orig[i] != c:
                i += 1
            if i == len(orig):
                break
            matched += 1
            i += 1
        check(matched == len(got_chunks) and matched >= 0.8 * len(orig),
              "raw: %d of %s's %d chunks, each as recorded and in order (%d not)" %
              (len(got_chunks), d["name"], len(orig), len(got_chunks) - matched))
    r = subprocess.run([ASVNAV, "filter", "--recording", imported, "--out",
                        os.path.join(TMP, "imported_filter")], capture_output=True, text=True,
                       timeout=60)
    check(r.returncode == 0 and " epochs" in r.stdout, "filter on the imported recording: " +
          (r.stdout + r.stderr).strip())

    fixes = got["/gps_data"]
    check(abs(rate_hz([m.header.stamp.to_sec() for m in fixes]) - 5.0) < 0.2 and
          all(m.header.frame_id == "gnss_link" and m.status.status >= 0 for m in fixes),
          "/gps_data at 5 Hz in gnss_link: %d" % len(fixes))
    check(all(m.position_covariance[0] > 0 and m.position_covariance[8] > 0 for m in fixes),
          "/gps_data covariance")
    check(abs(rate_hz([m.header.stamp.to_sec() for m in got["/gnss/heading"]]) - 5.0) < 0.2,
          "gnss/heading at 5 Hz")
    thr = got["/thruster/state"]
    check(abs(rate_hz([m.header.stamp.to_sec() for m in thr]) - 20.0) < 1.0 and
          all(abs(m.effort[0] - 30.0) < 1.0 and abs(m.position[0] - math.radians(36)) < 0.01
              for m in thr),
          "thruster/state at 20 Hz, 30 N at 36 deg (%d)" % len(thr))
    odom = got["/odometry"]
    check(abs(rate_hz([m.header.stamp.to_sec() for m in odom]) - 200.0) < 2.0,
          "odometry at 200 Hz: %d" % len(odom))
    check(all(m.header.frame_id == "map" and m.child_frame_id == "base_link" for m in odom),
          "odometry map -> base_link")
    check(len(got["/pose"]) == len(odom), "pose with every odometry")
    tfs = [t for m in got["/tf"] for t in m.transforms]
    check(len(tfs) == len(odom) and all(t.header.frame_id == "map" and
                                        t.child_frame_id == "base_link" for t in tfs),
          "tf map -> base_link with every odometry")
    statics = {t.child_frame_id for m in got["/tf_static"] for t in m.transforms}
    check(statics == {"imu_link", "gnss_link"}, "tf_static base_link -> %s" % statics)
    diags = got["/diagnostics"]
    check(DURATION_S - 3 <= len(diags) <= DURATION_S + 1, "diagnostics at 1 Hz: %d" % len(diags))
    last = {kv.key: kv.value for kv in diags[-1].status[0].values}
    check(last.get("mode") == "navigating" and abs(float(last["imu_rate_hz"]) - 200) < 5 and
          last.get("rejected_stim300_crc") == "0" and last.get("rejected_nmea") == "0",
          "diagnostics: %s" % last)
    check(len(got["/map_origin"]) == 1, "map_origin once (latched)")

    # Covariances: symmetric, positive variances; ENU/FLU order (frames.h).
    for m in (odom[len(odom) // 2], odom[-1]):
        c = m.pose.covariance
        C = numpy.array(c).reshape(6, 6)
        ev = numpy.linalg.eigvalsh(C)
        check(numpy.abs(C - C.T).max() <= 1e-15 * numpy.abs(C).max() and ev.min() > 0 and
              numpy.abs(C[:3, 3:]).max() > 0,
              "pose covariance symmetric, positive definite, with position-attitude terms: "
              "eigenvalues %s, largest cross term %g" % (ev, numpy.abs(C[:3, 3:]).max()))
        check(all(m.twist.covariance[7 * i] > 0 for i in range(6)), "twist variances positive")
    # The estimates against the truth after convergence (from 18 s on; tests/apps/live_cli_test):
    # position within 0.1 m, roll and pitch within 0.05 deg, heading within 0.15 deg. The
    # stamps map to UTC through gnss/time_reference.
    offs = sorted(m.time_ref.to_sec() - m.header.stamp.to_sec() for m in got["/gnss/time_reference"])
    to_truth = offs[len(offs) // 2] - START_UTC
    with open(os.path.join(rec, "manifest.json")) as f:
        man = json.load(f)["simulation"]
    origin_sim = (man["origin_lat_deg"], man["origin_lon_deg"], man["origin_h_ellipsoid_m"])
    o = got["/map_origin"][0]
    origin_map = (o.latitude, o.longitude, o.altitude)
    with open(os.path.join(sim, "truth.csv")) as f:
        truth = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    dt = truth[1]["t_s"] - truth[0]["t_s"]
    worst = {"pos": 0.0, "rp": 0.0, "head": 0.0, "pos_sigma": 0.0}
    checked = 0
    for m in odom:
        t = m.header.stamp.to_sec() + to_truth
        i = int(t / dt)
        if t < 18.0 or i + 1 >= len(truth):
            continue
        w = t / dt - i
        a, b = truth[i], truth[i + 1]
        at = {k: a[k] + w * (b[k] - a[k]) for k in a}
        north, east, _ = truth_in_map(origin_sim, origin_map, (at["x_n_m"], at["y_n_m"], at["z_n_m"]))
        p = m.pose.pose.position
        worst["pos"] = max(worst["pos"], math.hypot(p.x - east, p.y - north))
        roll, pitch, yaw = euler_zyx(m.pose.pose.orientation)
        worst["rp"] = max(worst["rp"], abs(math.degrees(roll - at["phi_rad"])),
                          abs(math.degrees(-pitch - at["theta_rad"])))
        worst["head"] = max(worst["head"], abs(math.degrees(wrap(math.pi / 2 - yaw - at["psi_rad"]))))
        worst["pos_sigma"] = max(worst["pos_sigma"], math.sqrt(m.pose.covariance[0]),
                                 math.sqrt(m.pose.covariance[7]))
        checked += 1
    print("worst after 18 s:", worst, "over", checked, "epochs", flush=True)
    check(checked > 0.9 * 200 * (DURATION_S - 18.5), "estimates checked: %d" % checked)
    check(worst["pos"] < 0.1 and worst["rp"] < 0.05 and worst["head"] < 0.15,
          "estimates against the truth: %s" % worst)
    # The published position sigma is that of an RTK-aided estimate: centimetres.
    check(0.001 < worst["pos_sigma"] < 0.1, "position sigma %.4f m" % worst["pos_sigma"])

    # The fusion-only mode (fusion.launch) on the recording's sensor topics, played by rosbag
    # from a bag of asvnav export-bag: the node publishes the estimates of the bag's epochs. Not
    # equal to them: ROS keeps no order across topics, and a fix that overtakes or falls behind
    # an IMU message changes the epochs estimated before it (docs/ros.md, "Fusion-only mode"),
    # by at most its innovation, within 5 cm for RTK fixes of cm sigma (3 sigma of 1-2 cm).
    bag = os.path.join(TMP, "sim.bag")
    r = subprocess.run([ASVNAV, "export-bag", "--recording", rec, "--out", bag],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, "export-bag: " + (r.stdout + r.stderr).strip())
    got["/odometry"] = []
    fusion = start(["roslaunch", "asvnav", "fusion.launch", "config:=" + config,
                    "duration_s:=%g" % (FUSION_PLAY_S + 2)],
                   dict(env, ROS_PACKAGE_PATH=PACKAGE), "fusion.log")
    time.sleep(1.5)  # the node up and subscribed
    play = start(["rosbag", "play", "--quiet", "-u", str(FUSION_PLAY_S), bag, "--topics",
                  "/imu/data", "/imu/inclinometer", "/gnss/fix", "/gnss/heading", "/gnss/vel",
                  "/thruster/state"], env, "play.log")
    try:
        rc = fusion.wait(FUSION_PLAY_S + 15)
    except subprocess.TimeoutExpired:
        rc = None
    try:
        play.wait(FUSION_PLAY_S + 5)
    except subprocess.TimeoutExpired:
        pass
    time.sleep(0.5)
    out = log_of("fusion.log")
    check(rc == 0 and "fusion of the sensor topics" in out,
          "the fusion mode ran under roslaunch and stopped (rc %s): %s" % (rc, out[-2000:]))
    fused = {m.header.stamp.to_nsec(): m for m in got["/odometry"]}
    import rosbag
    with rosbag.Bag(bag) as b:
        ref = {m.header.stamp.to_nsec(): m for _, m, _ in b.read_messages(topics=["/odometry"])}
    common = [t for t in fused if t in ref]
    # From 5 s after the fusion's first epoch: it may start a few messages later than the bag
    # (those before its subscriptions connected), so its first estimates start from other fixes.
    settled = [t for t in common if t >= min(common, default=0) + 5e9]
    worst_f = max((math.hypot(fused[t].pose.pose.position.x - ref[t].pose.pose.position.x,
                              fused[t].pose.pose.position.y - ref[t].pose.pose.position.y)
                   for t in settled), default=float("inf"))
    check(len(common) == len(fused) and len(fused) > 0.8 * 200 * (FUSION_PLAY_S - 2),
          "fusion: %d estimates, each at an epoch of the bag" % len(fused))
    check(worst_f < 0.05, "fusion: position within 5 cm of the bag's estimates after 5 s: %.3g m "
          "over %d epochs" % (worst_f, len(settled)))
    rospy.signal_shutdown("done")


def on_alarm(signum, frame):
    raise TimeoutError("node_test: out of time")


if __name__ == "__main__":
    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(100)  # inside ctest's TIMEOUT, so the finally below always runs
    try:
        main()
    except Exception as e:
        FAILURES.append(repr(e))
        print("FAIL", repr(e), flush=True)
    finally:
        stop_all()
    if FAILURES:
        print("%d failed; logs in %s" % (len(FAILURES), TMP))
        sys.exit(1)
    shutil.rmtree(TMP, ignore_errors=True)
    print("all passed")
