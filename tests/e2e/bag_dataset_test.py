#!/usr/bin/env python3
"""tools/user/bag2carmen on a real log: the Intel Research Lab log as
a ROS 2 bag, as a robot records it, converts and maps within 0.003 m of the
CARMEN log.

  bag_dataset_test.py RBPF_SLAM BAG2CARMEN SOURCE_DIR

The bag (mcap): each FLASER scan at its stamp in frame `laser`, mounted 0.2 m
ahead of base_link and 0.1 m to its left, turned by 0.05 rad, on /tf_static;
the odometry as /tf odom -> base_link at the scans' times (the log's ODOM
lines carry arrival times: the scans' own odometry is the stream), base_link
the mounting behind the logged laser pose. Converted, it maps with the same
seed and N as the log itself; its error (base_link's trajectory moved to the
laser, the frame of the log's relations) must be within 0.003 m of the log's.
Exit 77 (skipped) without rosbags or the dataset ($RBPF_DATASETS, else
SOURCE_DIR/../shared/datasets).
"""

import os
import shutil
import subprocess
import sys
import tempfile

try:
    from bag_writer import read_log, trajectory_at_laser, write_bag  # beside this file
except ImportError as e:
    print("SKIP: no rosbags/numpy (%s): run tools/setup-venv.sh" % e)
    sys.exit(77)

BIN, CONV, SOURCE = sys.argv[1], sys.argv[2], sys.argv[3]
MOUNT = (0.2, 0.1, 0.05)


def dataset(name):
    for d in (os.environ.get("RBPF_DATASETS"), os.path.join(SOURCE, "..", "shared", "datasets")):
        if d and os.path.exists(os.path.join(d, name)):
            return os.path.join(d, name)
    return None


def run(*cmd):
    p = subprocess.run(list(cmd), capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        raise SystemExit("FAIL: %s exited %d" % (" ".join(cmd), p.returncode))
    return p.stdout


def map_and_evaluate(log, out, relations, mount=None):
    run(BIN, "map", log, "--out", out, "--particles", "30", "--seed", "0", "--quiet")
    trajectory = os.path.join(out, "trajectory.txt")
    if mount:
        trajectory_at_laser(trajectory, mount, os.path.join(out, "at_laser.txt"))
        trajectory = os.path.join(out, "at_laser.txt")
    text = run(BIN, "eval", trajectory, "--relations", relations)
    return float(next(l for l in text.splitlines() if "translational error" in l).split()[2])


def main():
    log, relations = dataset("intel.clf.gz"), dataset("intel.relations")
    if not log or not relations:
        print("SKIP: intel.clf.gz / intel.relations not in $RBPF_DATASETS or ../shared/datasets")
        return 77
    tmp = tempfile.mkdtemp()
    try:
        scans, _ = read_log(log)
        if any(s[2] is None for s in scans):
            raise SystemExit("FAIL: a scan without odometry")
        odom = [(s[0], s[2]) for s in scans]
        bag = os.path.join(tmp, "intel_bag")
        write_bag(bag, "mcap", scans, odom, "tf", mount=MOUNT)
        converted = os.path.join(tmp, "intel.clf")
        print(run(sys.executable, CONV, bag, "-o", converted).strip())
        e_log = map_and_evaluate(log, os.path.join(tmp, "log"), relations)
        e_bag = map_and_evaluate(converted, os.path.join(tmp, "bag"), relations, MOUNT)
        ok = abs(e_bag - e_log) <= 0.003
        print("%s: Intel as a ROS 2 bag (/tf odometry, laser mounted at %s): %.4f m vs the log's %.4f m "
              "(within 0.003)" % ("ok" if ok else "FAIL", MOUNT, e_bag, e_log))
        return 0 if ok else 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
