#!/usr/bin/env python3
"""tools/user/bag2carmen end to end: bags written with `rosbags` itself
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
(Kümmerle metric; for C, base_link's trajectory moved to the laser) must be
within 0.005 m of the log's. C is also converted to an LCM log (--lcm) and
replayed into `rbpf-slam live` with the --laser-offset bag2carmen prints:
within 0.005 m of C mapped from its CARMEN log. And the errors a user meets: no LaserScan, two of
them, no odometry, a broken tf chain, a truncated bag.
Exit 77 (skipped) without the rosbags package.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time

try:
    from bag_writer import BagWriter, read_log, trajectory_at_laser, write_bag  # beside this file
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


def error_of(trajectory, relations):
    out = run(BIN, "eval", trajectory, "--relations", relations).stdout
    return float(next(l for l in out.splitlines() if "translational error" in l).split()[2])


def convert_and_map(tmp, bag, name, *options):
    log = os.path.join(tmp, name + ".clf")
    p = run(sys.executable, CONV, bag, "-o", log, *options)
    print(p.stdout.strip())
    run(BIN, "map", log, "--out", os.path.join(tmp, name), "--particles", "30", "--quiet")
    return os.path.join(tmp, name, "trajectory.txt"), p.stdout


def replay_live(tmp, lcm_log, name, laser_offset):
    """`rbpf-slam live` fed the LCM log by lcm-logplayer (20x) on a private
    multicast port; returns its trajectory."""
    url = "udpm://239.255.76.67:%d?ttl=0" % (17000 + (os.getpid() * 7) % 20000)
    out = os.path.join(tmp, name)
    with open(out + ".log", "w") as log:
        live = subprocess.Popen([BIN, "live", "--out", out, "--particles", "30", "--lcm-url", url, "--idle-exit", "4",
                                 "--max-pending", "100000", "--no-publish", "--laser-offset"] + list(laser_offset),
                                stdout=log, stderr=subprocess.STDOUT)
        for _ in range(100):
            if "live:" in open(out + ".log").read():
                break
            time.sleep(0.2)
        run("lcm-logplayer", "-s", "20", "-l", url, lcm_log)
        rc = live.wait(timeout=300)
    print(open(out + ".log").read().strip())
    check("live on the LCM log exits 0", rc == 0)
    return os.path.join(out, "trajectory.txt")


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

        # A: ROS 1, /odom. B: ROS 2 sqlite3, /tf, the laser frame at the robot.
        bag_a, bag_b = os.path.join(tmp, "a.bag"), os.path.join(tmp, "b_bag")
        write_bag(bag_a, "ros1", scans, odom, "odom")
        write_bag(bag_b, "sqlite3", scans, odom, "tf", mount=(0.0, 0.0, 0.0))
        for name, bag, what in (("a", bag_a, "A, ROS 1 bag with /odom"), ("b", bag_b, "B, ROS 2 sqlite3 bag with /tf")):
            traj, _ = convert_and_map(tmp, bag, name)
            e = error_of(traj, rel)
            check("%s: %.4f m vs the log's %.4f m (within 0.005)" % (what, e, e_log), abs(e - e_log) <= 0.005)

        # C: ROS 2 mcap, the laser 0.2 m ahead and upside down.
        mount = (0.2, 0.0, 0.0)
        bag_c = os.path.join(tmp, "c_bag")
        write_bag(bag_c, "mcap", scans, odom, "odom", mount=mount, upside_down=True)
        lcm_c = os.path.join(tmp, "c.lcmlog")
        traj, out = convert_and_map(tmp, bag_c, "c", "--lcm", lcm_c)
        check("C: bag2carmen says the laser is upside down", "upside down" in out)
        at_laser = os.path.join(tmp, "c_laser.txt")
        trajectory_at_laser(traj, mount, at_laser)
        e_c = error_of(at_laser, rel)
        check("C, ROS 2 mcap, laser 0.2 m ahead and upside down: %.4f m vs %.4f m (within 0.005)" % (e_c, e_log),
              abs(e_c - e_log) <= 0.005)

        # C again, through LCM: bag2carmen --lcm, replayed into live with the --laser-offset it prints.
        if shutil.which("lcm-logplayer") is None:
            print("skipped: C through LCM (no lcm-logplayer: apt-get install liblcm-bin)")
        else:
            offset = out.split("--laser-offset ")[1].split()[:3]
            check("C: bag2carmen gives live the mounting (--laser-offset %s)" % " ".join(offset),
                  [round(float(v), 6) for v in offset] == [0.2, 0.0, 0.0])
            trajectory_at_laser(replay_live(tmp, lcm_c, "c_live", offset), mount, at_laser)
            e = error_of(at_laser, rel)
            check("C through LCM into live: %.4f m vs the bag's log mapped %.4f m (within 0.005)" % (e, e_c),
                  abs(e - e_c) <= 0.005)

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
            if kind == "ros1":
                write_bag(bag, kind, wscans, wodom, "odom")
            else:
                write_bag(bag, kind, wscans, wodom, "tf", mount=(0.0, 0.0, 0.0))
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
        # Every scan after the odometry ends: an error, and no output left behind.
        late = os.path.join(tmp, "late.bag")
        w = BagWriter(late, "ros1")
        w.odometry(1000.0, (0.0, 0.0, 0.0))
        w.odometry(1001.0, (0.1, 0.0, 0.0))
        w.scan("/scan", 1005.0, "base_link", [1.0] * 10, 0.0, 0.1)
        w.close()
        late_lcm = os.path.join(tmp, "late.lcmlog")
        fails_with(late, "no scan lies within the odometry's time span", "--lcm", late_lcm)
        left = [f for f in (os.path.join(tmp, "x.clf"), os.path.join(tmp, "x.clf.partial"), late_lcm)
                if os.path.exists(f)]
        check("a failed conversion leaves no output (%s)" % (", ".join(left) or "none left"), not left)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("%d failure(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
