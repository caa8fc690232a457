#!/usr/bin/env python3
"""Bandwidth of a `rbpf-slam map --publish` run at real-time playback.

  tools/research/lcm-bandwidth.py SUMMARY.json LOG.clf[.gz]

Reads the per-channel byte counts summary.json keeps under "lcm" and the
log's duration (first to last laser timestamp), and prints a markdown table:
what the stream costs when the log plays at its own pace (the bytes do not
depend on the playback speed: maps are published every N filter updates).
"""
import gzip
import json
import sys


def log_duration_s(path):
    opener = gzip.open if path.endswith(".gz") else open
    first = last = None
    with opener(path, "rt", errors="replace") as f:
        for line in f:
            tok = line.split()
            if len(tok) < 2 or tok[0] not in ("FLASER", "ROBOTLASER1"):
                continue
            try:
                t = float(tok[-3])  # ipc_timestamp ipc_hostname logger_timestamp
            except ValueError:
                continue
            first = t if first is None else first
            last = t
    if first is None:
        sys.exit("%s: no laser lines" % path)
    return last - first


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    summary = json.load(open(sys.argv[1]))
    if "lcm" not in summary:
        sys.exit("%s: no \"lcm\" section (was the run made with --publish?)" % sys.argv[1])
    duration = log_duration_s(sys.argv[2])
    channels = summary["lcm"]["channels"]
    print("| channel | messages | bytes | largest message (B) | KB/s at real time |")
    print("|---|---:|---:|---:|---:|")
    total = 0
    for name in sorted(channels):
        c = channels[name]
        total += c["bytes"]
        print("| %s | %d | %d | %s | %.2f |" % (name, c["messages"], c["bytes"],
                                                c.get("max_message_bytes", "-"), c["bytes"] / duration / 1e3))
    print("| **all** | | %d | | **%.2f** |" % (total, total / duration / 1e3))
    print()
    print("Log %s: %.1f s, %d scans, %d filter updates, %d map versions." % (
        sys.argv[2].split("/")[-1], duration, summary["scans"]["read"], summary["filter"]["updates"],
        summary["lcm"]["map_versions"]))


if __name__ == "__main__":
    main()
