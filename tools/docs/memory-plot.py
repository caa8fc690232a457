#!/usr/bin/env python3
"""Memory over time of one `rbpf-slam map` run, from its summary.json.

  tools/docs/memory-plot.py SUMMARY.json OUT.png [--title TEXT]

Plots the filter's own count (map tiles, trajectory, total) and the process
RSS, sampled every 25 updates (summary.json "memory_trace"), with the area the
best particle's map covers, and prints the figures a long-run report needs:
peak RSS, and the growth of each series over the last half of the run, in MiB
(or m²) per 1000 updates.
"""
import argparse
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def slope_mib_per_kupdate(xs, ys):
    """Least-squares slope of ys (bytes) over xs (updates), in MiB per 1000 updates."""
    n = len(xs)
    if n < 2:
        return 0.0
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return 0.0 if sxx == 0 else sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx * 1000 / 2**20


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("summary")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    s = json.load(open(a.summary))
    cols = s["memory_trace"]["columns"]
    rows = s["memory_trace"]["rows"]
    if len(rows) < 2:
        sys.exit("%s: fewer than 2 memory samples" % a.summary)
    col = {c: [r[i] for r in rows] for i, c in enumerate(cols)}
    rss = s.get("rss_trace", {})
    if rss.get("update") == col["update"]:
        col["rss_bytes"] = rss["rss_bytes"]
    upd = col["update"]
    series = [("RSS", "rss_bytes", "tab:red"), ("filter total", "filter_bytes", "tab:blue"),
              ("map tiles", "map_bytes", "tab:green"), ("trajectory + scans", "trajectory_bytes", "tab:orange")]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, key, color in series:
        if key in col:
            ax.plot(upd, [b / 2**20 for b in col[key]], label=label, color=color)
    ax.set_xlabel("filter update")
    ax.set_ylabel("MiB")
    if "map_area_m2" in col:
        ax2 = ax.twinx()
        ax2.plot(upd, col["map_area_m2"], "--", color="tab:gray", label="explored area (best map)")
        ax2.set_ylabel("explored area [m²] (dashed)")
        ax2.set_ylim(bottom=0)
        ax2.legend(loc="lower right")
    ax.set_title(a.title or s.get("log", ""), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)

    half = len(upd) // 2
    print("samples: %d (updates %d..%d), particles %d..%d" % (len(upd), upd[0], upd[-1],
                                                              min(col["particles"]), max(col["particles"])))
    print("peak RSS: %.1f MiB; filter at the end: %.1f MiB" % (s["memory"]["peak_rss_bytes"] / 2**20,
                                                                col["filter_bytes"][-1] / 2**20))
    for label, key, _ in series:
        if key in col:
            print("%-20s first %.1f MiB, max %.1f MiB, last %.1f MiB; slope over the last half: %.2f MiB / 1000 "
                  "updates" % (label, col[key][0] / 2**20, max(col[key]) / 2**20, col[key][-1] / 2**20,
                               slope_mib_per_kupdate(upd[half:], col[key][half:])))
    if "map_area_m2" in col:
        area = col["map_area_m2"]
        print("explored area        first %.0f m², last %.0f m²; slope over the last half: %.0f m² / 1000 updates"
              % (area[0], area[-1], slope_mib_per_kupdate(upd[half:], area[half:]) * 2**20))
    print("wrote", a.out)


if __name__ == "__main__":
    main()
