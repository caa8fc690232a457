#!/usr/bin/env python3
"""Where a trajectory's error comes from: the Kümmerle et al. (2009) mean
translational error split by the loops the relations span.

  tools/research/loop-errors.py RELATIONS TRAJECTORY... --loop NAME:LEAVE_S:RETURN_S ...

A relation whose earlier time is before LEAVE_S and whose later time is after
RETURN_S (seconds since the trajectory's first pose) spans that loop: its
error is large exactly when the loop was not closed. Each relation counts for
the first loop it spans, else for "rest". The columns are contributions to
the mean (sum of the group's errors / all relations), so they add up to it.
Poses are the nearest in time to each relation's times, within 0.5 s, as
`rbpf-slam eval` takes them; the mean equals eval's.

With --profile BIN_S, each loop's relations are also listed by their later
time, in bins of BIN_S seconds: the error of the first bins is the offset the
robot came back with, and a loop that closes shows it falling in later bins
(an open loop keeps it).
"""
import argparse
import bisect
import math
import sys


def numeric_rows(path, fields, expected):
    """The first `fields` numbers of each line that is not blank or a # comment."""
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            try:
                if len(parts) < fields:
                    raise ValueError
                yield [float(v) for v in parts[:fields]]
            except ValueError:
                sys.exit(f"{path}:{n}: expected '{expected}', got {line.strip()!r}")


def read_trajectory(path):
    return sorted(tuple(v) for v in numeric_rows(path, 4, "timestamp x y theta"))


def read_relations(path):
    return [(v[0], v[1], v[2], v[3], v[7]) for v in numeric_rows(path, 8, "t1 t2 x y z roll pitch yaw")]


def between(a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    return (c * dx + s * dy, -s * dx + c * dy, b[2] - a[2])


def nearest(times, rows, t, max_offset_s=0.5):
    i = bisect.bisect_left(times, t)
    best = min((j for j in (i - 1, i) if 0 <= j < len(rows)), key=lambda j: abs(times[j] - t))
    return rows[best][1:] if abs(times[best] - t) <= max_offset_s else None


def parse_loop(text):
    try:
        name, leave, back = text.split(":")
        return name, float(leave), float(back)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--loop wants NAME:LEAVE_S:RETURN_S, got {text!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("relations")
    ap.add_argument("trajectories", nargs="+")
    ap.add_argument("--loop", type=parse_loop, action="append", default=[])
    ap.add_argument("--profile", type=float, metavar="BIN_S",
                    help="list each loop's errors by the relations' later time, in bins of BIN_S s")
    a = ap.parse_args()
    if a.profile is not None and not a.profile > 0:
        ap.error(f"--profile wants a positive bin width in seconds, got {a.profile}")
    relations = read_relations(a.relations)
    names = [n for n, _, _ in a.loop] + ["rest"]
    print("| trajectory | matched | mean [m] | " + " | ".join(names) + " |")
    print("|---|---|---|" + "---|" * len(names))
    profiles = []
    for path in a.trajectories:
        rows = read_trajectory(path)
        if not rows:
            sys.exit(f"{path}: no poses")
        times = [r[0] for r in rows]
        t0 = times[0]
        sums = [0.0] * len(names)
        counts = [0] * len(names)
        matched = 0
        later = [[] for _ in a.loop]  # per loop: (later time, error)
        for t1, t2, x, y, _yaw in relations:
            p1, p2 = nearest(times, rows, t1), nearest(times, rows, t2)
            if p1 is None or p2 is None:
                continue
            d = between(p1, p2)
            err = math.hypot(d[0] - x, d[1] - y)  # |δ.xy - δ*.xy|
            matched += 1
            lo, hi = min(t1, t2) - t0, max(t1, t2) - t0
            k = next((i for i, (_, leave, back) in enumerate(a.loop) if lo < leave and hi > back), len(a.loop))
            sums[k] += err
            counts[k] += 1
            if k < len(a.loop):
                later[k].append((hi, err))
        if not matched:
            sys.exit(f"{path}: no relation matched a pose")
        cells = [f"{s / matched:.3f} ({c})" for s, c in zip(sums, counts)]
        print(f"| {path} | {matched} | {sum(sums) / matched:.3f} | " + " | ".join(cells) + " |")
        if a.profile is not None:
            profiles.append((path, later))
    for path, later in profiles:
        for (name, _, _), errors in zip(a.loop, later):
            print(f"\n{path}, loop {name}: its relations by their later time\n")
            print("| later time [s] | relations | mean error [m] | max [m] |")
            print("|---|---|---|---|")
            bins = {}
            for hi, err in errors:
                bins.setdefault(math.floor(hi / a.profile), []).append(err)
            for b in sorted(bins):
                e = bins[b]
                print(f"| {b * a.profile:g}-{(b + 1) * a.profile:g} | {len(e)} | "
                      f"{sum(e) / len(e):.3f} | {max(e):.3f} |")


if __name__ == "__main__":
    main()
