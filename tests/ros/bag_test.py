#!/usr/bin/python3
"""asvnav's bags without a ROS master (docs/ros.md, "Bags", "Tests"): a simulated recording
through `asvnav export-bag`, read with Debian's rosbag (python3-rosbag); `asvnav import-bag` of
its raw bytes back into a recording, and `asvnav filter --bag` (the fusion-only mode's path) on
it, each against `asvnav filter` on the recording; and the importer's errors.

Usage: bag_test.py ASVNAV_BIN SOURCE_DIR. Every check prints ok or FAIL; the exit status is 1 if
any failed."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile


import reference_recording

ASVNAV, SRC = sys.argv[1:3]
TMP = tempfile.mkdtemp(prefix="asvnav_bag_test_")
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)


def asvnav(*args, timeout=120):
    return subprocess.run([ASVNAV] + list(args), capture_output=True, text=True, timeout=timeout)


def read_estimates(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        return head, [row for row in r]


def last_digit(x):
    """One unit in the 9th significant digit of x: the resolution of estimates.csv (to_chars_g9)."""
    return 10.0 ** (math.floor(math.log10(abs(x))) - 8) if x != 0 else 0.0


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def counters(s):
    keys = ["epochs", "imu_samples", "gnss_epochs", "predict_steps", "imu_gaps", "replays",
            "replayed_epochs", "restarts", "gnss_outages", "gnss_no_fix"]
    return {k: s[k] for k in keys}, s["updates"]


def simulate():
    return os.path.join(reference_recording.simulate(ASVNAV, SRC, TMP), "recording")


def raw_bytes_md5():
    """genmsg's MD5 of asvnav/RawBytes from ros/msg/RawBytes.msg (std_msgs/Header from rospy's
    std_msgs), as catkin's message generation would compute it."""
    import genmsg
    import genmsg.gentools
    import genmsg.msg_loader
    from std_msgs.msg import Header
    d = os.path.join(TMP, "msg", "std_msgs")
    os.makedirs(d)
    with open(os.path.join(d, "Header.msg"), "w") as f:
        f.write(Header._full_text)
    search = {"std_msgs": [d], "asvnav": [os.path.join(SRC, "ros/msg")]}
    ctx = genmsg.MsgContext.create_default()
    spec = genmsg.msg_loader.load_msg_by_type(ctx, "asvnav/RawBytes", search)
    genmsg.msg_loader.load_depends(ctx, spec, search)
    return genmsg.gentools.compute_md5(ctx, spec)


def compare_estimates(a_dir, b_dir, what, exact):
    """estimates.csv of b against a, row by row, all columns but the time (the bag's stamps are
    UTC, the simulated recording's host clock starts at 0). exact: the same text; else each value
    within one unit of its 9th significant digit (the CSV's rounding of two values that differ by
    less than 1e-9 in SI units; docs/ros.md, "Tests", derives that bound) plus 1e-9."""
    ha, ra = read_estimates(os.path.join(a_dir, "estimates.csv"))
    hb, rb = read_estimates(os.path.join(b_dir, "estimates.csv"))
    check(ha == hb and len(ra) == len(rb) and len(ra) > 5000,
          "%s: the same %d epochs (%d)" % (what, len(ra), len(rb)))
    worst, where = 0.0, None
    differ = 0
    for i, (x, y) in enumerate(zip(ra, rb)):
        for k in range(1, len(ha)):
            if x[k] == y[k]:
                continue
            differ += 1
            if exact:
                worst, where = float("inf"), (i, ha[k], x[k], y[k])
                continue
            u, v = float(x[k]), float(y[k])
            if math.isnan(u) and math.isnan(v):
                continue
            excess = abs(u - v) - (max(last_digit(u), last_digit(v)) + 1e-9)
            if excess > worst or where is None:
                worst, where = max(worst, excess), (i, ha[k], x[k], y[k])
    check(worst <= 0.0, "%s: estimates %s (%d values differ in the CSV; worst %s)" %
          (what, "identical" if exact else "within the CSV's rounding", differ, where))
    ca, ua = counters(summary(a_dir))
    cb, ub = counters(summary(b_dir))
    check(ca == cb and ua == ub, "%s: the same counts %s, %s" % (what, ca, cb))


def main():
    import rosbag
    rec = simulate()
    with open(os.path.join(rec, "manifest.json")) as f:
        manifest = json.load(f)

    # asvnav filter on the recording: the reference.
    ref = os.path.join(TMP, "filter_rec")
    r = asvnav("filter", "--recording", rec, "--out", ref)
    check(r.returncode == 0, "filter on the recording: " + r.stderr.strip())

    # export-bag, read with rosbag.
    bag = os.path.join(TMP, "sim.bag")
    r = asvnav("export-bag", "--recording", rec, "--out", bag)
    check(r.returncode == 0 and os.path.isfile(bag) and not os.path.exists(bag + ".part"),
          "export-bag: " + (r.stdout + r.stderr).strip())
    b = rosbag.Bag(bag)
    info = b.get_type_and_topic_info().topics
    expect = {"/imu/data": "sensor_msgs/Imu", "/imu/inclinometer": "geometry_msgs/Vector3Stamped",
              "/gnss/fix": "sensor_msgs/NavSatFix", "/gnss/heading": "sensor_msgs/Imu",
              "/gnss/vel": "geometry_msgs/TwistWithCovarianceStamped",
              "/gnss/time_reference": "sensor_msgs/TimeReference",
              "/thruster/state": "sensor_msgs/JointState", "/odometry": "nav_msgs/Odometry",
              "/pose": "geometry_msgs/PoseWithCovarianceStamped", "/tf": "tf2_msgs/TFMessage",
              "/tf_static": "tf2_msgs/TFMessage", "/map_origin": "sensor_msgs/NavSatFix",
              "/raw": "asvnav/RawBytes"}
    check({t: i.msg_type for t, i in info.items()} == expect,
          "the bag's topics and types: %s" % {t: i.msg_type for t, i in info.items()})
    n = {t: i.message_count for t, i in info.items()}
    est_rows = len(read_estimates(os.path.join(ref, "estimates.csv"))[1])
    check(n.get("/odometry") == est_rows and n.get("/pose") == est_rows and n.get("/tf") == est_rows,
          "odometry, pose and tf for every epoch of filter (%d): %s" % (est_rows, n))
    check(abs(n.get("/imu/data", 0) - 200 * 30) <= 10 and n.get("/imu/inclinometer") == n.get("/imu/data"),
          "imu/data and imu/inclinometer at 200 Hz for 30 s: %s" % n.get("/imu/data"))
    check(abs(n.get("/gnss/fix", 0) - 5 * 30) <= 2 and n.get("/gnss/heading") == n.get("/gnss/fix"),
          "gnss/fix and gnss/heading at 5 Hz: %s" % n.get("/gnss/fix"))
    check(n.get("/tf_static") == 1 and n.get("/map_origin") == 1, "tf_static and map_origin once")
    # The raw bytes: every device's file, byte for byte, chunk for chunk; the message's MD5 is
    # genmsg's.
    md5 = raw_bytes_md5()
    conn = [c for c in b._connections.values() if c.topic == "/raw"]
    check(len(conn) == 1 and conn[0].md5sum == md5,
          "asvnav/RawBytes MD5 %s is genmsg's %s" % (conn[0].md5sum if conn else None, md5))
    data, chunks, last_t = {}, {}, None
    ordered = True
    for _, m, t in b.read_messages(topics=["/raw"]):
        data.setdefault(m.device, bytearray()).extend(m.data)
        chunks[m.device] = chunks.get(m.device, 0) + 1
        ordered = ordered and (last_t is None or t > last_t)
        last_t = t
    for d in manifest["devices"]:
        with open(os.path.join(rec, d["file"]), "rb") as f:
            check(bytes(data.get(d["name"], b"")) == f.read() and chunks.get(d["name"]) == d["chunks"],
                  "raw: %s's %d bytes in %d chunks" % (d["name"], d["bytes"], d["chunks"]))
    check(ordered, "record times increase strictly")
    # Frames and stamps: UTC (the recording's start), REP 103.
    _, o, _ = next(b.read_messages(topics=["/odometry"]))
    check(o.header.frame_id == "map" and o.child_frame_id == "base_link" and
          abs(o.header.stamp.to_sec() - 1780308000.0) < 60, "odometry map -> base_link, UTC stamps")
    b.close()

    # import-bag: the raw bytes back into a recording; filter on it gives the same estimates.
    imp = os.path.join(TMP, "imported")
    r = asvnav("import-bag", "--bag", bag, "--out", imp)
    check(r.returncode == 0 and not os.path.exists(imp + ".part"),
          "import-bag: " + (r.stdout + r.stderr).strip())
    with open(os.path.join(imp, "manifest.json")) as f:
        m2 = json.load(f)
    for d in manifest["devices"]:
        d2 = [x for x in m2["devices"] if x["name"] == d["name"]]
        same = d2 and d2[0]["protocol"] == d["protocol"] and d2[0]["chunks"] == d["chunks"]
        if same:
            with open(os.path.join(rec, d["file"]), "rb") as f, \
                    open(os.path.join(imp, d2[0]["file"]), "rb") as g:
                same = f.read() == g.read()
        check(bool(same), "import-bag: %s's bytes, chunks and protocol" % d["name"])
    out = os.path.join(TMP, "filter_imported")
    r = asvnav("filter", "--recording", imp, "--out", out)
    check(r.returncode == 0, "filter on the imported recording: " + r.stderr.strip())
    if r.returncode == 0:
        compare_estimates(ref, out, "filter on the imported recording", exact=True)

    # filter --bag: the fusion-only mode's path on the bag's sensor topics.
    out = os.path.join(TMP, "filter_bag")
    r = asvnav("filter", "--bag", bag, "--out", out)
    check(r.returncode == 0, "filter --bag: " + r.stderr.strip())
    if r.returncode == 0:
        compare_estimates(ref, out, "filter --bag (fusion)", exact=False)

    # The importer's errors: one line, exit 1 (2 for usage), nothing written.
    def import_fails(bagfile, expect, what, code=1, out=None):
        out = out or os.path.join(TMP, "bad_" + what.replace(" ", "_"))
        r = asvnav("import-bag", "--bag", bagfile, "--out", out)
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        check(r.returncode == code and len(lines) == 1 and expect in lines[0] and
              not os.path.exists(out + ".part") and (not os.path.exists(out) or out == imp),
              "import-bag, %s: exit %d with one message (rc %d): %s" %
              (what, code, r.returncode, r.stderr.strip()))

    truncated = os.path.join(TMP, "truncated.bag")
    with open(bag, "rb") as f, open(truncated, "wb") as g:
        g.write(f.read()[: os.path.getsize(bag) // 2])
    import_fails(truncated, "truncated.bag", "a truncated bag")
    # A bag without the raw topic, and one whose stim300 time goes backwards.
    no_raw = os.path.join(TMP, "no_raw.bag")
    backwards = os.path.join(TMP, "backwards.bag")
    with rosbag.Bag(bag) as src, rosbag.Bag(no_raw, "w") as a, rosbag.Bag(backwards, "w") as c:
        raws = []
        for topic, m, t in src.read_messages(topics=["/raw", "/imu/data"]):
            if topic == "/imu/data" and len(raws) < 50:
                a.write(topic, m, t)
            elif topic == "/raw" and len(raws) < 50:
                raws.append((m, t))
        stim = [i for i, (m, _) in enumerate(raws) if m.device == "stim300"]
        i, j = stim[3], stim[4]
        raws[i][0].header.stamp, raws[j][0].header.stamp = raws[j][0].header.stamp, raws[i][0].header.stamp
        for m, t in raws:
            c.write("/raw", m, t)
    import_fails(no_raw, "no messages on /raw", "a bag without /raw")
    import_fails(backwards, "stim300's time goes backwards", "time going backwards")
    import_fails(bag, "exists", "an existing --out", code=2, out=imp)
    check(os.path.isfile(os.path.join(imp, "manifest.json")), "the existing --out is untouched")


try:
    main()
finally:
    if FAILURES:
        print("%d checks failed; files kept in %s" % (len(FAILURES), TMP), flush=True)
    else:
        shutil.rmtree(TMP, ignore_errors=True)
sys.exit(1 if FAILURES else 0)
