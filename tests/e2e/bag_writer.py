"""Writes ROS 1 and ROS 2 bags with `rosbags` itself from a CARMEN log, for
the bag2carmen tests (bag_test.py, bag_dataset_test.py).

write_bag(path, kind, scans, odom, ...) is the one way they are made: the
scans with their ranges at their own stamps; the odometry as nav_msgs/Odometry
on /odom or as /tf odom -> base_link, from `odom` (time, pose) messages; the
laser in base_link, or in `laser` mounted by /tf_static (planar offset, height,
upside down).
"""

import gzip
import math

import numpy as np
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer as Writer2
from rosbags.typesys import Stores, get_typestore


def read_log(path):
    """Scans (time, ranges, odometry, start angle, increment) and ODOM lines (time, pose) of a CARMEN log
    (FLASER or ROBOTLASER1 with the laser at the robot; gzipped if it ends in .gz)."""
    scans, odom = [], []
    for line in (gzip.open(path, "rt") if path.endswith(".gz") else open(path)):
        f = line.split()
        if not f:
            continue
        if f[0] == "FLASER":  # n beams over 180 degrees from -90 (n - 1 intervals when n is odd, as CarmenReader)
            n = int(f[1])
            ranges = [float(v) for v in f[2:2 + n]]
            pose = tuple(float(v) for v in f[2 + n + 3:2 + n + 6])
            inc = math.pi / (n - 1) if n % 2 == 1 and n > 1 else math.pi / n
            scans.append((float(f[2 + n + 6]), ranges, pose, -math.pi / 2, inc))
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


def write_bag(path, kind, scans, odom, odometry="odom", mount=None, height_m=0.3, upside_down=False):
    """A bag of kind ros1 / sqlite3 / mcap from read_log's scans (taken at the
    laser's pose, the log's odometry) and odometry messages `odom`. odometry:
    "odom" (nav_msgs/Odometry on /odom) or "tf" (/tf odom -> base_link).
    mount None: the scans are in base_link; else the laser frame `laser` sits
    at the planar offset `mount` (x, y, yaw) from base_link (on /tf_static, at
    height_m, rolled by pi when upside_down, which reverses its beams), and
    the odometry is base_link's, `mount` behind the logged pose."""
    w = BagWriter(path, kind)
    if mount is not None:
        w.tf("/tf_static", scans[0][0] - 1.0, "base_link", "laser", (mount[0], mount[1], height_m), mount[2],
             roll=math.pi if upside_down else 0.0)
    back = inverse(mount) if mount is not None else None
    events = [(t, 0, p) for t, p in odom] + [(s[0], 1, s) for s in scans]
    for t, what, v in sorted(events, key=lambda e: (e[0], e[1])):
        if what == 0:
            base = compose(v, back) if back else v
            if odometry == "odom":
                w.odometry(t, base)
            else:
                w.tf("/tf", t, "odom", "base_link", (base[0], base[1], 0.0), base[2])
        elif upside_down:
            # Robot-frame beam i at a + i inc is laser-frame -a - i inc when upside down.
            w.scan("/scan", t, "laser", v[1], -v[3], -v[4])
        else:
            w.scan("/scan", t, "base_link" if mount is None else "laser", v[1], v[3], v[4])
    w.close()


def trajectory_at_laser(trajectory, mount, out):
    """A trajectory file (t x y theta per line) of base_link moved to the laser
    `mount` ahead of it: the frame the log's own poses and relations are in."""
    with open(out, "w") as f:
        for line in open(trajectory):
            v = line.split()
            if len(v) != 4 or v[0].startswith("#"):
                continue
            p = compose((float(v[1]), float(v[2]), float(v[3])), mount)
            f.write("%s %.6f %.6f %.6f\n" % (v[0], p[0], p[1], p[2]))
