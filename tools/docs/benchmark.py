#!/usr/bin/env python3
"""Benchmarks rbpf-slam: time, speed-up and memory vs particles and threads.

Runs `rbpf-slam map` for every dataset x N (particles) x T (threads), scores
each run's trajectory with `rbpf-slam eval` against the log's relations (so no
speed figure comes without equal-accuracy evidence), and writes

  OUT_DIR/runs.csv          one row per run (every repeat)
  OUT_DIR/summary.csv       one row per dataset, N, T (repeats reduced)
  OUT_DIR/time_per_update.png   (a) ms per update vs N, one line per T
  OUT_DIR/speedup.png           (b) speed-up vs N per T (the paper's Fig. 4)
  OUT_DIR/peak_rss.png          (c) peak RSS vs N
  DOCS (docs/BENCHMARKS.md) the tables (like the paper's Table II) and the
                            figures, copied to docs/bench/ beside it

All numbers come from one invocation of this tool, so the speed-ups are
ratios of runs made minutes apart on the same machine. Runs are interleaved
(for each N and repeat: T = 1, 2, ... back-to-back) to spread machine drift
over the thread counts evenly. Speed-up(T) = time(1 thread) / time(T threads)
for the same dataset and N, both whole-run (summary.json time_s.total) and
per-update (time_s.updates). Progress goes to stderr.

Usage:
    tools/setup-venv.sh      # once: .venv with numpy and matplotlib
    .venv/bin/python tools/docs/benchmark.py [--datasets intel,aces]
        [--particles 30,60,90 | --particles 30:300:30] [--threads 1,2,all]
        [--repeats 1] [--stat min|median] [--seed 0] [--memory-budget 1GiB]
        [--time-budget-min M] [--out-dir out/bench] [--docs docs/BENCHMARKS.md]
        [--bin build/src/app/rbpf-slam]
    # an explicit log instead of named datasets (e.g. a simulated one):
    .venv/bin/python tools/docs/benchmark.py --log /tmp/x/office.clf \\
        [--relations /tmp/x/office.relations] --particles 10,20 --threads 1,2

With --memory-budget, a run whose particle count the budget capped is marked
"capped" and larger N are not run for that dataset: N goes "up to what the
budget allows". --time-budget-min stops starting new N once that many minutes
have passed (the N in progress is finished for all T, so its ratios exist).
"""
import argparse
import csv
import datetime
import hashlib
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV_PYTHON = os.path.join(ROOT, ".venv", "bin", "python")

# Upstream GMapping's time on the Intel log on this project's machine, as given
# in the benchmark issue; it is a reference figure, not measured by this tool.
UPSTREAM_MS_PER_PARTICLE_UPDATE = 2.1
UPSTREAM_DATASET = "intel"

PHASES = ["motion", "matching", "weighting", "resampling", "map_update"]
RUN_COLUMNS = [
    "dataset", "particles", "threads", "repeat", "order", "started_utc", "wall_s",
    "time_total_s", "time_updates_s"] + [f"time_{p}_s" for p in PHASES] + [
    "updates", "update_ms_mean", "update_ms_max", "particle_updates", "ms_per_particle_update",
    "particles_final", "threads_reported", "budget_capped", "particle_changes",
    "peak_rss_bytes", "filter_bytes", "trans_m_mean", "trans_m_std",
    "rot_deg_mean", "rot_deg_std", "relations_matched", "relations", "run_dir"]
SUMMARY_COLUMNS = [
    "dataset", "particles", "threads", "repeats", "stat", "updates", "time_total_s",
    "time_updates_s", "update_ms", "ms_per_particle_update", "speedup_total",
    "speedup_updates", "peak_rss_bytes", "filter_bytes", "particles_final",
    "budget_capped", "trans_m_mean", "rot_deg_mean"] + [f"time_{p}_s" for p in PHASES]


# ---------------------------------------------------------------- arguments

def parse_particles(text):
    """'30,60,90' or 'START:STOP:STEP' (STOP inclusive) -> sorted unique ints."""
    values = []
    for part in text.split(","):
        part = part.strip()
        if ":" in part:
            start, stop, step = (int(x) for x in part.split(":"))
            values += list(range(start, stop + 1, step))
        elif part:
            values.append(int(part))
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"bad particle list: {text!r}")
    return sorted(set(values))


def parse_threads(text):
    """'1,2,all' -> sorted unique ints, 'all' = os.cpu_count(); 1 is always in."""
    values = set()
    for part in text.split(","):
        part = part.strip().lower()
        if part == "all":
            values.add(os.cpu_count() or 1)
        elif part:
            values.add(int(part))
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"bad thread list: {text!r}")
    if 1 not in values:
        progress("adding threads=1: speed-up is measured against one thread")
        values.add(1)
    return sorted(values)


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--datasets", default="intel",
                    help="comma-separated log names in the dataset folder (default intel)")
    ap.add_argument("--dataset-dir", default=os.environ.get(
        "RBPF_DATASETS", os.path.join(ROOT, "..", "shared", "datasets")),
        help="folder of NAME.clf.gz + NAME.relations (default $RBPF_DATASETS or ../shared/datasets)")
    ap.add_argument("--log", help="benchmark this log file instead of --datasets")
    ap.add_argument("--relations", help="relations for --log (default: LOG's stem + .relations if present)")
    ap.add_argument("--particles", type=parse_particles, default=parse_particles("30,60,90"),
                    help="N list, '30,60,90' or '30:300:30' (default 30,60,90)")
    ap.add_argument("--threads", type=parse_threads, default=None,
                    help="thread counts, 'all' = logical CPUs (default 1,2,all)")
    ap.add_argument("--repeats", type=int, default=1, help="runs per dataset, N, T (default 1)")
    ap.add_argument("--stat", choices=["min", "median"], default="min",
                    help="how repeats are reduced, per time column (default min)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--memory-budget", help="passed to rbpf-slam map, e.g. 1GiB")
    ap.add_argument("--time-budget-min", type=float,
                    help="start no new N after this many minutes")
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "out", "bench"))
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs", "BENCHMARKS.md"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "src", "app", "rbpf-slam"))
    a = ap.parse_args(argv)
    if a.threads is None:
        a.threads = parse_threads("1,2,all")
    if a.repeats < 1:
        ap.error("--repeats must be at least 1")
    if a.relations and not a.log:
        ap.error("--relations needs --log")
    return a


# ---------------------------------------------------------------- environment

def progress(msg):
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def git(*args):
    try:
        return subprocess.run(["git", "-C", ROOT, *args], check=True, capture_output=True,
                              text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def load_average():
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def busy_note(load, cpus):
    """A warning when the 1-minute load says other work shared the CPUs."""
    try:
        busy = float(load.split()[0]) >= 0.5 * (cpus or 1)
    except (ValueError, IndexError):
        return ""
    return " (**busy machine: other work was running, timings are noisy**)" if busy else ""


def binary_id(binary):
    """(build time, short sha256) of the rbpf-slam binary."""
    with open(binary, "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()[:12]
    built = datetime.datetime.fromtimestamp(os.path.getmtime(binary), datetime.timezone.utc)
    return built.strftime("%Y-%m-%d %H:%M:%S UTC"), digest


def machine_info(binary):
    """What every figure and table is stamped with."""
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    built, digest = binary_id(binary)
    return {
        "cpu": cpu_model(),
        "logical_cpus": os.cpu_count(),
        "usable_cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "os": f"{platform.system()} {platform.release()}",
        "commit": commit,
        "dirty": dirty,
        "commit_label": commit + (" + uncommitted changes" if dirty else ""),
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "binary": os.path.relpath(binary, ROOT),
        "binary_built": built,
        "binary_sha256": digest,
        "load_start": load_average(),
        "omp_env": " ".join(f"{k}={v}" for k, v in sorted(os.environ.items())
                            if k.startswith(("OMP_", "GOMP_"))) or "none set",
    }


def resolve_logs(a):
    """[(name, log path, relations path or None)] to benchmark."""
    if a.log:
        stem = os.path.basename(a.log)
        for ext in (".gz", ".clf"):
            stem = stem[:-len(ext)] if stem.endswith(ext) else stem
        rel = a.relations
        if rel is None:
            guess = os.path.join(os.path.dirname(a.log), stem + ".relations")
            rel = guess if os.path.exists(guess) else None
        return [(stem, a.log, rel)]
    logs = []
    for name in (n.strip() for n in a.datasets.split(",") if n.strip()):
        log = next((os.path.join(a.dataset_dir, name + ext) for ext in (".clf.gz", ".clf")
                    if os.path.exists(os.path.join(a.dataset_dir, name + ext))), None)
        if log is None:
            sys.exit(f"benchmark: no {name}.clf.gz or {name}.clf in {a.dataset_dir}")
        rel = os.path.join(a.dataset_dir, name + ".relations")
        logs.append((name, log, rel if os.path.exists(rel) else None))
    return logs


# ---------------------------------------------------------------- running

def run_map(a, log, run_dir, particles, threads):
    """One `rbpf-slam map`; returns (summary dict, wall seconds)."""
    cmd = [a.bin, "map", log, "--out", run_dir, "--particles", str(particles),
           "--threads", str(threads), "--seed", str(a.seed), "--quiet"]
    if a.memory_budget:
        cmd += ["--memory-budget", a.memory_budget]
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"benchmark: {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f), wall


def run_eval(a, relations, run_dir):
    """Accuracy of the run's trajectory, or None without relations."""
    if not relations:
        return None
    out = os.path.join(run_dir, "eval.json")
    cmd = [a.bin, "eval", "--relations", relations, os.path.join(run_dir, "trajectory.txt"),
           "--json", out]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"benchmark: {' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    with open(out) as f:
        return json.load(f)


def particle_updates(requested, updates, changes):
    """Sum over updates of the particle count (updates x N unless the budget changed N)."""
    total, n, prev = 0, requested, 0
    for c in sorted(changes, key=lambda c: c["update"]):
        total += n * (c["update"] - prev)
        n, prev = c["to"], c["update"]
    return total + n * (updates - prev)


def run_row(name, particles, threads, repeat, order, started, wall, s, ev, run_dir):
    """Flattens one run's summary.json (+ eval JSON) into a runs.csv row."""
    t, f, mem = s["time_s"], s["filter"], s["memory"]
    changes = s.get("memory_budget", {}).get("particle_changes", [])
    updates = f["updates"]
    p_updates = particle_updates(particles, updates, changes)
    row = {
        "dataset": name, "particles": particles, "threads": threads, "repeat": repeat,
        "order": order, "started_utc": started, "wall_s": wall,
        "time_total_s": t["total"], "time_updates_s": t["updates"],
        "updates": updates, "update_ms_mean": s["update_ms"]["mean"],
        "update_ms_max": s["update_ms"]["max"],
        "particle_updates": p_updates,
        "ms_per_particle_update": t["updates"] * 1000 / p_updates if p_updates else None,
        "particles_final": f["particles_final"], "threads_reported": f["threads"],
        "budget_capped": bool(changes) or f["particles_final"] != particles,
        "particle_changes": len(changes),
        "peak_rss_bytes": mem["peak_rss_bytes"], "filter_bytes": mem["filter_bytes"],
        "run_dir": os.path.relpath(run_dir, ROOT),
    }
    row.update({f"time_{p}_s": t.get(p) for p in PHASES})
    if ev:
        row.update({"trans_m_mean": ev["trans_m"]["mean"], "trans_m_std": ev["trans_m"]["std"],
                    "rot_deg_mean": ev["rot_deg"]["mean"], "rot_deg_std": ev["rot_deg"]["std"],
                    "relations_matched": ev["matched"], "relations": ev["relations"]})
    return row


def run_all(a, logs):
    """Every run, interleaved: dataset > N > repeat > T. Returns runs.csv rows."""
    rows, order, t0 = [], 0, time.monotonic()
    total = len(logs) * len(a.particles) * a.repeats * len(a.threads)
    for name, log, rel in logs:
        for n in a.particles:
            if a.time_budget_min and time.monotonic() - t0 > a.time_budget_min * 60:
                progress(f"time budget of {a.time_budget_min} min spent: no N >= {n} for {name}")
                break
            capped = False
            for rep in range(a.repeats):
                for threads in a.threads:
                    order += 1
                    run_dir = os.path.join(a.out_dir, "runs", name, f"N{n}-T{threads}-r{rep}")
                    started = datetime.datetime.now(datetime.timezone.utc).strftime("%H:%M:%S")
                    progress(f"run {order}/{total}: {name} N={n} T={threads} repeat {rep + 1}/{a.repeats}")
                    summary, wall = run_map(a, log, run_dir, n, threads)
                    ev = run_eval(a, rel, run_dir)
                    row = run_row(name, n, threads, rep, order, started, wall, summary, ev, run_dir)
                    rows.append(row)
                    capped |= row["budget_capped"]
                    if row["threads_reported"] != threads:
                        progress(f"  WARNING: asked for {threads} threads, run reports "
                                 f"{row['threads_reported']}")
                    progress(describe_run(row))
            if capped:
                progress(f"{name}: the memory budget capped N={n}; no larger N")
                break
    return rows


def describe_run(r):
    acc = f", error {r['trans_m_mean']:.4f} m" if r.get("trans_m_mean") is not None else ""
    cap = f", CAPPED to {r['particles_final']}" if r["budget_capped"] else ""
    return (f"  total {r['time_total_s']:.2f} s, updates {r['time_updates_s']:.2f} s "
            f"({r['updates']} updates, {r['update_ms_mean']:.2f} ms each), "
            f"peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB{acc}{cap}")


# ---------------------------------------------------------------- reducing

def reduce_runs(rows, stat):
    """Per (dataset, N, T): times reduced over repeats by `stat`, speed-ups vs T=1."""
    pick = min if stat == "min" else statistics.median
    groups = {}
    for r in rows:
        groups.setdefault((r["dataset"], r["particles"], r["threads"]), []).append(r)
    summary = []
    for (name, n, threads), rs in groups.items():
        def red(key):
            vals = [r[key] for r in rs if r.get(key) is not None]
            return pick(vals) if vals else None

        def mean(key):
            vals = [r[key] for r in rs if r.get(key) is not None]
            return statistics.fmean(vals) if vals else None

        updates, p_updates = rs[0]["updates"], rs[0]["particle_updates"]
        t_upd = red("time_updates_s")
        summary.append({
            "dataset": name, "particles": n, "threads": threads, "repeats": len(rs), "stat": stat,
            "updates": updates,
            "time_total_s": red("time_total_s"), "time_updates_s": t_upd,
            "update_ms": t_upd * 1000 / updates if updates else None,
            "ms_per_particle_update": t_upd * 1000 / p_updates if p_updates else None,
            "peak_rss_bytes": max(r["peak_rss_bytes"] for r in rs),
            "filter_bytes": max(r["filter_bytes"] for r in rs),
            "particles_final": min(r["particles_final"] for r in rs),
            "budget_capped": any(r["budget_capped"] for r in rs),
            "trans_m_mean": mean("trans_m_mean"), "rot_deg_mean": mean("rot_deg_mean"),
            **{f"time_{p}_s": red(f"time_{p}_s") for p in PHASES},
        })
    base = {(s["dataset"], s["particles"]): s for s in summary if s["threads"] == 1}
    for s in summary:
        b = base.get((s["dataset"], s["particles"]))
        s["speedup_total"] = b["time_total_s"] / s["time_total_s"] if b else None
        s["speedup_updates"] = b["time_updates_s"] / s["time_updates_s"] if b else None
    return summary  # in run order: dataset, N, T


def write_csv(path, columns, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt_csv(r.get(k)) for k in columns})


def fmt_csv(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return "" if v is None else v


# ---------------------------------------------------------------- plots

def import_pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def stamp(info, threads):
    return (f"{info['cpu']}, {info['logical_cpus']} logical CPUs | commit {info['commit_label']} | "
            f"threads {', '.join(map(str, threads))} | {info['date']}")


def series(summary, name, threads, key):
    pts = [(s["particles"], s[key]) for s in summary
           if s["dataset"] == name and s["threads"] == threads and s[key] is not None]
    return [p[0] for p in pts], [p[1] for p in pts]


def figure(plt, datasets, title, info, threads):
    fig, axes = plt.subplots(1, len(datasets), figsize=(6.4 * len(datasets), 4.6), squeeze=False)
    fig.suptitle(title)
    fig.text(0.5, 0.01, stamp(info, threads), ha="center", fontsize=7, color="0.35")
    return fig, axes[0]


def finish(fig, ax, name, ylabel, summary):
    ax.set_title(name)
    ns = sorted({s["particles"] for s in summary if s["dataset"] == name})
    if 0 < len(ns) <= 12:
        ax.set_xticks(ns)
    ax.set_xlabel("particles N")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    fig.tight_layout(rect=(0, 0.04, 1, 1))


def plot_time_per_update(plt, summary, datasets, threads, info, path):
    fig, axes = figure(plt, datasets, "(a) time per update vs particles", info, threads)
    for ax, name in zip(axes, datasets):
        for t in threads:
            ax.plot(*series(summary, name, t, "update_ms"), "o-", label=f"{t} thread{'s' * (t > 1)}")
        ax.set_ylim(bottom=0)
        finish(fig, ax, name, "ms per update (time_s.updates / updates)", summary)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_speedup(plt, summary, datasets, threads, info, path):
    fig, axes = figure(plt, datasets, "(b) speed-up vs particles (time 1 thread / time T threads)",
                       info, threads)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, name in zip(axes, datasets):
        for i, t in enumerate(t for t in threads if t > 1):
            c = colors[i % len(colors)]
            ax.plot(*series(summary, name, t, "speedup_total"), "o-", color=c,
                    label=f"{t} threads, whole run")
            ax.plot(*series(summary, name, t, "speedup_updates"), "s--", color=c,
                    label=f"{t} threads, updates only")
            ax.axhline(t, color=c, linestyle=":", linewidth=1, label=f"ideal {t}x")
        ax.axhline(1, color="0.5", linewidth=1)
        ax.set_ylim(0, max(ax.get_ylim()[1], max(threads) * 1.1))
        finish(fig, ax, name, "speed-up", summary)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_peak_rss(plt, summary, datasets, threads, info, path):
    fig, axes = figure(plt, datasets, "(c) peak RSS vs particles", info, threads)
    for ax, name in zip(axes, datasets):
        for t in threads:
            x, y = series(summary, name, t, "peak_rss_bytes")
            ax.plot(x, [v / 2**20 for v in y], "o-", label=f"peak RSS, {t} thread{'s' * (t > 1)}")
        x, y = series(summary, name, threads[0], "filter_bytes")
        ax.plot(x, [v / 2**20 for v in y], "k^--", label="counted filter memory (filter_bytes)")
        ax.set_ylim(bottom=0)
        finish(fig, ax, name, "MiB", summary)
    fig.savefig(path, dpi=110)
    plt.close(fig)


PLOTS = [("time_per_update.png", plot_time_per_update), ("speedup.png", plot_speedup),
         ("peak_rss.png", plot_peak_rss)]


def make_plots(summary, datasets, threads, info, out_dir):
    plt = import_pyplot()
    paths = []
    for filename, fn in PLOTS:
        path = os.path.join(out_dir, filename)
        fn(plt, summary, datasets, threads, info, path)
        paths.append(path)
    return paths


# ---------------------------------------------------------------- markdown

def f2(v, spec=".2f", suffix=""):
    return "—" if v is None else f"{v:{spec}}{suffix}"


def lookup(summary, name, n, t):
    return next((s for s in summary if (s["dataset"], s["particles"], s["threads"]) == (name, n, t)),
                None)


def table_time(summary, name, ns, threads, key, unit, spd_key):
    """Table II layout: rows N; a time column per T, then a speed-up column per T > 1."""
    multi = [t for t in threads if t > 1]
    head = ["N"] + [f"{t} thr. [{unit}]" for t in threads] + [f"speed-up {t} thr." for t in multi]
    lines = ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
    for n in ns:
        cells = [n_cell(summary, name, n)]
        cells += [f2(getattr_or(lookup(summary, name, n, t), key)) for t in threads]
        cells += [f2(getattr_or(lookup(summary, name, n, t), spd_key), suffix="×") for t in multi]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def getattr_or(s, key):
    return None if s is None else s.get(key)


def n_cell(summary, name, n):
    """'N', or 'N †' when the memory budget changed the particle count of some run."""
    capped = any(s["budget_capped"] for s in summary if (s["dataset"], s["particles"]) == (name, n))
    return f"{n} †" if capped else str(n)


CAPPED_NOTE = ("† the memory budget changed the particle count during these runs (see Memory); "
               "their times are for fewer particles than N.")


def table_per_particle(summary, name, ns):
    lines = ["| N | updates | time in updates, 1 thr. [s] | ms per particle per update (ours) "
             f"| upstream GMapping ({UPSTREAM_DATASET}, given) | ratio upstream / ours |",
             "|---:|---:|---:|---:|---:|---:|"]
    for n in ns:
        s = lookup(summary, name, n, 1)
        if s is None:
            continue
        ours = s["ms_per_particle_update"]
        ratio = UPSTREAM_MS_PER_PARTICLE_UPDATE / ours if ours else None
        note = "" if name == UPSTREAM_DATASET else " (other log)"
        lines.append(f"| {n_cell(summary, name, n)} | {s['updates']} "
                     f"| {f2(s['time_updates_s'])} | {f2(ours, '.3f')} "
                     f"| ≈{UPSTREAM_MS_PER_PARTICLE_UPDATE} | {f2(ratio, '.1f', '×')}{note} |")
    return lines


def table_phases(summary, name, ns, threads):
    """Where the whole-run time goes, per N and T (each column reduced over repeats)."""
    lines = ["| N | threads | total [s] | " + " | ".join(f"{p} [s]" for p in PHASES) + " |",
             "|---:|---:|---:|" + "---:|" * len(PHASES)]
    for n in ns:
        for t in threads:
            s = lookup(summary, name, n, t)
            if s is not None:
                lines.append(f"| {n_cell(summary, name, n)} | {t} | {f2(s['time_total_s'])} | "
                             + " | ".join(f2(s[f"time_{p}_s"], ".3f") for p in PHASES) + " |")
    return lines


def table_accuracy(summary, name, ns, threads):
    head = ["N"] + [f"{t} thr. trans. [m]" for t in threads] + [f"{t} thr. rot. [°]" for t in threads]
    lines = ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
    for n in ns:
        cells = [n_cell(summary, name, n)]
        cells += [f2(getattr_or(lookup(summary, name, n, t), "trans_m_mean"), ".4f") for t in threads]
        cells += [f2(getattr_or(lookup(summary, name, n, t), "rot_deg_mean"), ".3f") for t in threads]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def table_memory(summary, name, ns, threads):
    head = ["N", "particles final"] + [f"peak RSS {t} thr. [MiB]" for t in threads] + [
        "filter memory [MiB]", "budget capped"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---:|" * (len(head) - 1) + "---|"]
    for n in ns:
        rows = [lookup(summary, name, n, t) for t in threads]
        if rows[0] is None:
            continue
        cells = [str(n), str(min(r["particles_final"] for r in rows if r))]
        cells += [f2(r and r["peak_rss_bytes"] / 2**20, ".0f") for r in rows]
        cells += [f2(rows[0]["filter_bytes"] / 2**20, ".1f"),
                  "yes" if any(r and r["budget_capped"] for r in rows) else "no"]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def machine_lines(info, a, threads):
    return [
        f"- **Machine:** {info['cpu']}, {info['logical_cpus']} logical CPUs"
        + (f" ({info['usable_cpus']} usable)" if info["usable_cpus"] != info["logical_cpus"] else "")
        + f", {info['os']}",
        f"- **Commit:** `{info['commit_label']}`; binary `{info['binary']}` built {info['binary_built']}, "
        f"sha256 `{info['binary_sha256']}`"
        + (" — **WARNING: the binary changed during the benchmark; the runs mix builds**"
           if info.get("binary_changed") else ""),
        f"- **Date:** {info['date']}; load average (1/5/15 min) at start {info['load_start']}, "
        f"at end {info['load_end']}" + busy_note(info["load_start"], info["logical_cpus"]),
        f"- **Threads:** {', '.join(map(str, threads))} (OpenMP environment: {info['omp_env']}); "
        f"seed {a.seed}; repeats {a.repeats} "
        f"(times are the **{a.stat}** over repeats)"
        + (f"; memory budget {a.memory_budget}" if a.memory_budget else "; no memory budget"),
    ]


def write_docs(a, info, summary, logs, threads, png_paths, command):
    docs_dir = os.path.dirname(os.path.abspath(a.docs))
    img_dir = os.path.join(docs_dir, "bench")
    os.makedirs(img_dir, exist_ok=True)
    links = []
    for p in png_paths:
        dst = os.path.join(img_dir, os.path.basename(p))
        shutil.copyfile(p, dst)
        links.append(os.path.relpath(dst, docs_dir))
    stamp_lines = machine_lines(info, a, threads)
    lines = [
        "# Benchmarks: time, speed-up and memory vs particles and threads",
        "",
        "Generated by `tools/docs/benchmark.py`; do not edit by hand. Command:",
        "",
        f"    {command}",
        "",
        *stamp_lines,
        "",
        "All numbers below come from this one invocation. Runs were interleaved (for each N and "
        "repeat, every thread count back-to-back), so machine drift affects all thread counts alike. "
        "Speed-up = time(1 thread) / time(T threads), same log and N: *whole run* uses "
        "`time_s.total`, *updates* uses `time_s.updates` (the filter updates only). "
        "Accuracy is the mean error over the log's relations (Kümmerle et al. 2009) of the same runs.",
        "",
    ]
    for name, log, rel in logs:
        ns = sorted({s["particles"] for s in summary if s["dataset"] == name})
        if not ns:
            continue
        lines += [f"## {name}", "", f"Log `{os.path.basename(log)}`, relations "
                  + (f"`{os.path.basename(rel)}`" if rel else "none (no accuracy)") + ".", "",
                  "### Whole-run time (`time_s.total`) and speed-up", "",
                  *table_time(summary, name, ns, threads, "time_total_s", "s", "speedup_total"), "",
                  "### Time in filter updates (`time_s.updates`) and speed-up", "",
                  *table_time(summary, name, ns, threads, "time_updates_s", "s", "speedup_updates"),
                  "",
                  "### Time per phase (`time_s.*`)", "",
                  *table_phases(summary, name, ns, threads), "",
                  "### Time per particle per update, 1 thread", "",
                  "Ours = `time_s.updates` × 1000 / (sum over updates of the particle count, = "
                  "updates × N unless the memory budget changed N). The upstream figure "
                  f"(≈{UPSTREAM_MS_PER_PARTICLE_UPDATE} ms per particle per update) is **upstream "
                  f"GMapping's, on the {UPSTREAM_DATASET} log on this project's machine, as given in "
                  "the benchmark issue — not measured by this tool**.", "",
                  *table_per_particle(summary, name, ns), ""]
        if rel:
            lines += ["### Accuracy of the same runs (mean error over relations)", "",
                      *table_accuracy(summary, name, ns, threads), ""]
        lines += ["### Memory", "", *table_memory(summary, name, ns, threads), ""]
        if any(s["budget_capped"] for s in summary if s["dataset"] == name):
            lines += [CAPPED_NOTE, ""]
    titles = ["(a) Time per update vs N", "(b) Speed-up vs N per thread count (cf. the paper's Fig. 4)",
              "(c) Peak RSS vs N"]
    lines += ["## Figures", ""]
    fig_stamp = (f"Machine: {info['cpu']}, {info['logical_cpus']} logical CPUs; commit "
                 f"`{info['commit_label']}`; threads {', '.join(map(str, threads))}; {info['date']}.")
    for title, link in zip(titles, links):
        lines += [f"### {title}", "", f"![{title}]({link})", "", fig_stamp, ""]
    lines += ["Raw data: `runs.csv` (every run) and `summary.csv` (repeats reduced) in "
              f"`{os.path.relpath(os.path.abspath(a.out_dir), ROOT)}/`.", ""]
    # tools/docs/results.py keeps its own section in the same file: carried over.
    # Imported here: results.py imports this module at its top.
    from results import MARK_BEGIN as keep_begin, MARK_END as keep_end
    old = open(a.docs).read() if os.path.exists(a.docs) else ""
    if keep_begin in old and keep_end in old:
        lines += [old[old.index(keep_begin):old.index(keep_end) + len(keep_end)], ""]
    with open(a.docs, "w") as f:
        f.write("\n".join(lines))
    return "\n".join(lines)


def print_upstream_ratios(summary):
    """The 1-thread ms per particle per update against upstream's given figure."""
    for s in summary:
        if s["threads"] == 1 and s["ms_per_particle_update"]:
            ours = s["ms_per_particle_update"]
            note = "" if s["dataset"] == UPSTREAM_DATASET else f" (upstream figure is for {UPSTREAM_DATASET})"
            progress(f"{s['dataset']} N={s['particles']}: {ours:.3f} ms per particle per update at "
                     f"1 thread; upstream GMapping (given) {UPSTREAM_MS_PER_PARTICLE_UPDATE} -> "
                     f"ratio {UPSTREAM_MS_PER_PARTICLE_UPDATE / ours:.1f}x{note}")


# ---------------------------------------------------------------- main

def ensure_matplotlib():
    """Re-runs under .venv's python when this one lacks matplotlib."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        in_venv = os.path.realpath(sys.prefix) == os.path.realpath(os.path.join(ROOT, ".venv"))
        if os.path.exists(VENV_PYTHON) and not in_venv:
            os.execv(VENV_PYTHON, [VENV_PYTHON, os.path.abspath(__file__), *sys.argv[1:]])
        sys.exit("benchmark: matplotlib is missing; run tools/setup-venv.sh, then "
                 ".venv/bin/python tools/docs/benchmark.py ...")


def main():
    ensure_matplotlib()
    a = parse_args()
    a.bin = os.path.abspath(a.bin)
    if not os.access(a.bin, os.X_OK):
        sys.exit(f"benchmark: no rbpf-slam binary at {a.bin} (build it with tools/ci/build.sh)")
    command = "tools/docs/benchmark.py " + " ".join(sys.argv[1:])
    logs = resolve_logs(a)
    os.makedirs(a.out_dir, exist_ok=True)
    info = machine_info(a.bin)
    progress(f"{info['cpu']}, {info['logical_cpus']} logical CPUs, commit {info['commit_label']}, "
             f"load {info['load_start']}")
    progress(f"logs {', '.join(n for n, _, _ in logs)}; N {a.particles}; threads {a.threads}; "
             f"repeats {a.repeats} ({a.stat})")
    rows = run_all(a, logs)
    info["load_end"] = load_average()
    info["binary_changed"] = binary_id(a.bin) != (info["binary_built"], info["binary_sha256"])
    if info["binary_changed"]:
        progress("WARNING: the rbpf-slam binary changed during the benchmark; runs mix builds")
    summary = reduce_runs(rows, a.stat)
    write_csv(os.path.join(a.out_dir, "runs.csv"), RUN_COLUMNS, rows)
    write_csv(os.path.join(a.out_dir, "summary.csv"), SUMMARY_COLUMNS, summary)
    datasets = [n for n, _, _ in logs if any(s["dataset"] == n for s in summary)]
    pngs = make_plots(summary, datasets, a.threads, info, a.out_dir)
    doc = write_docs(a, info, summary, logs, a.threads, pngs, command)
    print(doc)
    print_upstream_ratios(summary)
    progress(f"wrote {a.out_dir}/runs.csv, summary.csv, {len(pngs)} PNGs and {a.docs}")


if __name__ == "__main__":
    main()
