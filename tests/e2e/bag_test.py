#!/usr/bin/env python3
"""tools/bag2carmen end to end (issue #17): bags written with `rosbags` itself
from the simulated office convert and map within 0.005 m of the CARMEN log.

  bag_test.py RBPF_SLAM BAG2CARMEN

The simulator writes the log (FLASER scans, each with its odometry) and its
odometry as a 50 Hz stream of its own (ODOM lines at exact times, 10 ms off the
scans). From them:
  A. ROS 1 .bag: /scan in base_link, nav_msgs/Odometry on /odom at 50 Hz;
  B. ROS 2 sqlite3: /scan in `laser`, odometry as /tf odom -> base_link at
     50 Hz, /tf_static base_link -> laser (identity);
  C. ROS 2 mcap: the laser mounted 0.2 m ahead of base_link and upside down
     (roll pi; its scans sweep clockwise: a negative angle_increment), /odom
     the odometry of base_link, 0.2 m behind the laser;
  D, E. a 270-degree laser (ROS 1, /odom) and a 360-degree one (ROS 2 mcap,
     /tf), from the simulator's ROBOTLASER1 logs (--fov-deg).
Each converts with bag2carmen and maps with `rbpf-slam map`; its error
(Kümmerle metric; for C against the relations moved into base_link) must be
within 0.005 m of the log's. And the errors a user meets: no LaserScan, two of
them, no odometry, a broken tf chain, a truncated bag.
Exit 77 (skipped) without the rosbags package.
"""

import math
import os
import shutil
import subprocess
import sys
import tempfile

try:
    import numpy as np
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
    from rosbags.typesys import Stores, get_typestore
except ImportError as e:
    print("SKIP: no rosbags/numpy (%s): run tools/setup-venv.sh" % e)
    sys.exit(77)

BIN, CONV = sys.argv[1], sys.argv[2]
failures = 0


def check(what, ok):
    global failures
    print("%s: %s" % ("ok" if ok else "FAIL", what))
    failures += 0 if ok else 1


def run(*cmd, expect=0):
    p = subprocess.run(list(cmd), capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        print(p.stdout, p.stderr)
        raise SystemExit("FAIL: %s exited %d" % (" ".join(cmd), p.returncode))
    return p


def read_log(path):
    """Scans (time, ranges, odometry, start angle, increment) and ODOM lines of a simulator log."""
    scans, odom = [], []
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "FLASER":  # 180 beams over 180 degrees from -90 (the simulator's default)
            n = int(f[1])
            ranges = [float(v) for v in f[2:2 + n]]
            pose = tuple(float(v) for v in f[2 + n + 3:2 + n + 6])
            scans.append((float(f[2 + n + 6]), ranges, pose, -math.pi / 2, math.pi / n))
        elif f[0] == "ROBOTLASER1":
            n, b = int(f[8]), 9 + int(f[8]) + 1
            ranges = [float(v) for v in f[9:9 + n]]
            pose = tuple(float(v) for v in f[b + 3:b + 6])
            scans.append((float(f[b + 11]), ranges, pose, float(f[2]), float(f[4])))
        elif f[0] == "ODOM":
            odom.append((float(f[7]), (float(f[1]), float(f[2]), float(f[3]))))
    return scans, odom


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], math.atan2(math.sin(a[2] + b[2]), math.cos(a[2] + b[2])))


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


class BagWriter:
    """One interface over the rosbag1 and rosbag2 writers."""

    def __init__(self, path, kind):
        self.kind = kind
        self.ts = get_typestore(Stores.ROS1_NOETIC if kind == "ros1" else Stores.ROS2_HUMBLE)
        if kind == "ros1":
            self.w = Writer1(path)
        else:
            self.w = Writer2(path, version=8, storage_plugin=StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3)
        self.w.open()
        self.conns = {}
        T = self.ts.types
        self.Time, self.Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
        self.T = T

    def stamp(self, t):
        sec = int(math.floor(t))
        return self.Time(sec=sec, nanosec=int(round((t - sec) * 1e9)) % 1000000000)

    def header(self, t, frame):
        if self.kind == "ros1":
            return self.Header(seq=0, stamp=self.stamp(t), frame_id=frame)
        return self.Header(stamp=self.stamp(t), frame_id=frame)

    def write(self, topic, msg, t):
        msgtype = msg.__msgtype__
        if topic not in self.conns:
            self.conns[topic] = self.w.add_connection(topic, msgtype, typestore=self.ts)
        data = self.ts.serialize_ros1(msg, msgtype) if self.kind == "ros1" else self.ts.serialize_cdr(msg, msgtype)
        self.w.write(self.conns[topic], int(round(t * 1e9)), data)

    def scan(self, topic, t, frame, ranges, angle_min, inc):
        T = self.T
        m = T["sensor_msgs/msg/LaserScan"](header=self.header(t, frame), angle_min=angle_min,
                                           angle_max=angle_min + inc * (len(ranges) - 1), angle_increment=inc,
                                           time_increment=0.0, scan_time=0.2, range_min=0.05, range_max=30.0,
                                           ranges=np.array(ranges, dtype=np.float32),
                                           intensities=np.array([], dtype=np.float32))
        self.write(topic, m, t)

    def quaternion(self, yaw, roll=0.0):
        """Yaw about z after roll about x: (cos y/2, 0, 0, sin y/2) (cos r/2, sin r/2, 0, 0)."""
        cr, sr, cy, sy = math.cos(roll / 2), math.sin(roll / 2), math.cos(yaw / 2), math.sin(yaw / 2)
        return self.T["geometry_msgs/msg/Quaternion"](x=cy * sr, y=sy * sr, z=sy * cr, w=cy * cr)

    def odometry(self, t, pose):
        T = self.T
        p = T["geometry_msgs/msg/Pose"](position=T["geometry_msgs/msg/Point"](x=pose[0], y=pose[1], z=0.0),
                                        orientation=self.quaternion(pose[2]))
        zero = np.zeros(36, dtype=np.float64)
        m = T["nav_msgs/msg/Odometry"](header=self.header(t, "odom"), child_frame_id="base_link",
                                       pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=p, covariance=zero),
                                       twist=T["geometry_msgs/msg/TwistWithCovariance"](
                                           twist=T["geometry_msgs/msg/Twist"](
                                               linear=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                                               angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)),
                                           covariance=zero))
        self.write("/odom", m, t)

    def tf(self, topic, t, parent, child, xyz, yaw, roll=0.0):
        T = self.T
        tr = T["geometry_msgs/msg/Transform"](translation=T["geometry_msgs/msg/Vector3"](x=xyz[0], y=xyz[1], z=xyz[2]),
                                              rotation=self.quaternion(yaw, roll))
        stamped = T["geometry_msgs/msg/TransformStamped"](header=self.header(t, parent), child_frame_id=child, transform=tr)
        self.write(topic, T["tf2_msgs/msg/TFMessage"](transforms=[stamped]), t)

    def close(self):
        self.w.close()


def error_of(trajectory, relations):
    out = run(BIN, "eval", trajectory, "--relations", relations).stdout
    return float(next(l for l in out.splitlines() if "translational error" in l).split()[2])


def convert_and_map(tmp, bag, name, *options):
    log = os.path.join(tmp, name + ".clf")
    p = run(sys.executable, CONV, bag, "-o", log, *options)
    print(p.stdout.strip())
    run(BIN, "map", log, "--out", os.path.join(tmp, name), "--particles", "30", "--quiet")
    return os.path.join(tmp, name, "trajectory.txt"), p.stdout


def main():
    tmp = tempfile.mkdtemp()
    try:
        sim = os.path.join(tmp, "sim.clf")
        run(BIN, "simulate", "--world", "office", "--duration", "150", "--odom-rate", "50", "--odom-phase", "0.01",
            "--out", sim)
        rel = os.path.join(tmp, "sim.relations")
        run(BIN, "map", sim, "--out", os.path.join(tmp, "direct"), "--particles", "30", "--quiet")
        e_log = error_of(os.path.join(tmp, "direct", "trajectory.txt"), rel)
        scans, odom = read_log(sim)
        print("log: %d scans, %d odometry lines, error %.4f m" % (len(scans), len(odom), e_log))

        # A: ROS 1, /odom.
        bag_a = os.path.join(tmp, "a.bag")
        w = BagWriter(bag_a, "ros1")
        events = [(t, "odom", p) for t, p in odom] + [(s[0], "scan", s) for s in scans]
        for t, kind, v in sorted(events, key=lambda e: e[0]):
            if kind == "odom":
                w.odometry(t, v)
            else:
                w.scan("/scan", t, "base_link", v[1], v[3], v[4])
        w.close()
        traj, _ = convert_and_map(tmp, bag_a, "a")
        e = error_of(traj, rel)
        check("A, ROS 1 bag with /odom: %.4f m vs the log's %.4f m (within 0.005)" % (e, e_log), abs(e - e_log) <= 0.005)

        # B: ROS 2 sqlite3, /tf.
        bag_b = os.path.join(tmp, "b_bag")
        w = BagWriter(bag_b, "sqlite3")
        w.tf("/tf_static", scans[0][0] - 1.0, "base_link", "laser", (0.0, 0.0, 0.3), 0.0)
        for t, kind, v in sorted(events, key=lambda e: e[0]):
            if kind == "odom":
                w.tf("/tf", t, "odom", "base_link", (v[0], v[1], 0.0), v[2])
            else:
                w.scan("/scan", t, "laser", v[1], v[3], v[4])
        w.close()
        traj, _ = convert_and_map(tmp, bag_b, "b")
        e = error_of(traj, rel)
        check("B, ROS 2 sqlite3 bag with /tf: %.4f m vs %.4f m (within 0.005)" % (e, e_log), abs(e - e_log) <= 0.005)

        # C: ROS 2 mcap, the laser 0.2 m ahead and upside down.
        mount = (0.2, 0.0, 0.0)
        bag_c = os.path.join(tmp, "c_bag")
        w = BagWriter(bag_c, "mcap")
        w.tf("/tf_static", scans[0][0] - 1.0, "base_link", "laser", (0.2, 0.0, 0.3), 0.0, roll=math.pi)
        for t, kind, v in sorted(events, key=lambda e: e[0]):
            if kind == "odom":
                w.odometry(t, compose(v, inverse(mount)))
            else:
                # Robot-frame beam i at -90 deg + i inc is laser-frame +90 deg - i inc when upside down.
                w.scan("/scan", t, "laser", v[1], -v[3], -v[4])
        w.close()
        traj, out = convert_and_map(tmp, bag_c, "c")
        check("C: bag2carmen says the laser is upside down", "upside down" in out)
        rel_base = os.path.join(tmp, "base.relations")
        with open(rel_base, "w") as f:
            for line in open(rel):
                v = line.split()
                r = compose(compose(mount, (float(v[2]), float(v[3]), float(v[7]))), inverse(mount))
                f.write("%s %s %.6f %.6f 0 0 0 %.6f\n" % (v[0], v[1], r[0], r[1], r[2]))
        e = error_of(traj, rel_base)
        check("C, ROS 2 mcap, laser 0.2 m ahead and upside down: %.4f m vs %.4f m (within 0.005)" % (e, e_log),
              abs(e - e_log) <= 0.005)

        # D, E: wider lasers, 270 degrees (ROS 1, /odom) and 360 degrees (ROS 2 mcap, /tf).
        for name, fov, kind in (("d", "270", "ros1"), ("e", "360", "mcap")):
            wide = os.path.join(tmp, name + "_sim.clf")
            run(BIN, "simulate", "--world", "office", "--duration", "150", "--odom-rate", "50", "--odom-phase", "0.01",
                "--fov-deg", fov, "--beams", "360", "--out", wide)
            wide_rel = os.path.join(tmp, name + "_sim.relations")
            run(BIN, "map", wide, "--out", os.path.join(tmp, name + "_direct"), "--particles", "30", "--quiet")
            e_wide = error_of(os.path.join(tmp, name + "_direct", "trajectory.txt"), wide_rel)
            wscans, wodom = read_log(wide)
            bag = os.path.join(tmp, name + ("_bag" if kind != "ros1" else ".bag"))
            w = BagWriter(bag, kind)
            if kind != "ros1":
                w.tf("/tf_static", wscans[0][0] - 1.0, "base_link", "laser", (0.0, 0.0, 0.3), 0.0)
            wevents = [(t, "odom", p) for t, p in wodom] + [(sc[0], "scan", sc) for sc in wscans]
            for t, what, v in sorted(wevents, key=lambda e: e[0]):
                if what == "odom":
                    if kind == "ros1":
                        w.odometry(t, v)
                    else:
                        w.tf("/tf", t, "odom", "base_link", (v[0], v[1], 0.0), v[2])
                else:
                    w.scan("/scan", t, "base_link" if kind == "ros1" else "laser", v[1], v[3], v[4])
            w.close()
            traj, _ = convert_and_map(tmp, bag, name)
            e = error_of(traj, wide_rel)
            check("%s, %s-degree scans (%s): %.4f m vs its log's %.4f m (within 0.005)" % (name.upper(), fov, kind, e, e_wide),
                  abs(e - e_wide) <= 0.005)

        # The errors a user meets.
        def fails_with(bag, text, *options):
            p = run(sys.executable, CONV, bag, "-o", os.path.join(tmp, "x.clf"), *options, expect=None)
            ok = p.returncode == 1 and text in p.stderr and "Traceback" not in p.stderr
            check("a clear error (%s): %s" % (text, p.stderr.strip()), ok)

        nolaser = os.path.join(tmp, "nolaser.bag")
        w = BagWriter(nolaser, "ros1")
        w.odometry(1000.0, (0.0, 0.0, 0.0))
        w.close()
        fails_with(nolaser, "no sensor_msgs/LaserScan topic")
        two = os.path.join(tmp, "two.bag")
        w = BagWriter(two, "ros1")
        w.scan("/front", 1000.0, "base_link", [1.0] * 10, 0.0, 0.1)
        w.scan("/back", 1000.0, "base_link", [1.0] * 10, 0.0, 0.1)
        w.odometry(1000.0, (0.0, 0.0, 0.0))
        w.close()
        fails_with(two, "several LaserScan topics")
        noodom = os.path.join(tmp, "noodom.bag")
        w = BagWriter(noodom, "ros1")
        w.scan("/scan", 1000.0, "base_link", [1.0] * 10, 0.0, 0.1)
        w.close()
        fails_with(noodom, "no odometry")
        fails_with(bag_b, "no tf chain from odom to base_footprint", "--base-frame", "base_footprint")
        truncated = os.path.join(tmp, "truncated.bag")
        with open(bag_a, "rb") as src, open(truncated, "wb") as dst:
            dst.write(src.read()[: os.path.getsize(bag_a) // 2])
        fails_with(truncated, "cannot read it")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failure(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
