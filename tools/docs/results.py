#!/usr/bin/env python3
"""Runs rbpf-slam on the benchmark logs over seeds and writes docs/RESULTS.md.

For each log and each setting (the defaults, with loop closure; and
`--preset gmapping`, GMapping's parameters without it), `rbpf-slam map` at
every seed, then `rbpf-slam eval --json`; the tables (mean, median and worst
over seeds, then every run) are made from summary.json and the eval JSON,
never typed by hand. One seed hides the spread: MIT Killian runs seeds 0-9,
the others 0-4. The maps of MIT at seed 0 in both settings are copied next to
the page; the back-end's cost goes into BENCHMARKS.md beside it (its own
section, replaced on every run). The runs of EXTRA (settings beyond these, each with its issue's
bound) are made with --extra. Usage:
    tools/docs/results.py [--datasets DIR] [--particles 30] [--threads 0] [--seeds 0-4]
                     [--mit-seeds 0-9] [--out docs/RESULTS.md] [--work out/results]
                     [--extra] [NAME ...]
"""
import argparse
import datetime
import json
import os
import shutil
import statistics
import subprocess
import sys

from benchmark import cpu_model  # one way to name the machine, shared with the benchmark

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_DATASETS = ["intel", "aces", "mit-killian"]
SETTINGS = [("defaults", []), ("--preset gmapping", ["--preset", "gmapping"])]
# Bounds on the mean translational error over seeds (and on the worst seed,
# where the issue gives one): the defaults' from the loop-closure issue, the
# preset's are the RBPF core's (GMapping parity; MIT: upstream GMapping's own).
BOUNDS = {
    ("intel", "defaults"): (0.027, None), ("aces", "defaults"): (0.045, None),
    ("mit-killian", "defaults"): (0.10, 0.20),
    ("intel", "--preset gmapping"): (0.040, None), ("aces", "--preset gmapping"): (0.050, None),
    ("mit-killian", "--preset gmapping"): (1.32, None),
}
GMAPPING = {"intel": "0.0397 ± 0.0344 m", "aces": "0.0506 ± 0.0492 m", "mit-killian": "1.32 ± 3.48 m"}
CARTOGRAPHER = {"intel": "0.0229", "aces": "0.0375", "mit-killian": "0.0395"}

# Runs beyond the settings above: (dataset, what, `map` options, bound).
N300 = ["--preset", "gmapping", "--particles", "300", "--memory-budget", "1GiB",
        "--set", "match_from_odometry=true"]
EXTRA = [("mit-killian", "gmapping preset, N = 300 in 1 GiB, match_from_odometry", N300, 0.122)]


def sh(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def seed_range(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", default=DEFAULT_DATASETS)
    ap.add_argument("--datasets", default=os.environ.get("RBPF_DATASETS",
                                                         os.path.join(ROOT, "..", "shared", "datasets")))
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "src", "app", "rbpf-slam"))
    ap.add_argument("--particles", type=int, default=30)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--seeds", type=seed_range, default=seed_range("0-4"), help="e.g. 0-4")
    ap.add_argument("--mit-seeds", type=seed_range, default=seed_range("0-9"), help="e.g. 0-9")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "RESULTS.md"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out", "results"))
    ap.add_argument("--extra", action="store_true", help="also the runs beyond the two settings")
    a = ap.parse_args()

    commit = sh(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).strip()
    dirty = sh(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"]).strip()

    def run(name, tag, options, seed):
        """map + eval of one log at one seed; None when the log is not there."""
        log = os.path.join(a.datasets, name + ".clf.gz")
        rel = os.path.join(a.datasets, name + ".relations")
        if not (os.path.exists(log) and os.path.exists(rel)):
            return None
        out = os.path.join(a.work, tag)
        print(f"mapping {name} {' '.join(options)} seed {seed} ...", file=sys.stderr)
        sh([a.bin, "map", log, "--out", out, "--threads", str(a.threads), "--quiet",
            "--particles", str(a.particles), "--seed", str(seed)] + options)
        sh([a.bin, "eval", "--relations", rel, os.path.join(out, "trajectory.txt"),
            "--json", os.path.join(out, "eval.json")])
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(out, "eval.json")) as f:
            ev = json.load(f)
        return {"seed": seed, "summary": summary, "eval": ev, "out": out}

    groups = []  # (name, setting, [runs])
    for name in a.names:
        if not os.path.exists(os.path.join(a.datasets, name + ".clf.gz")):
            print(f"skipping {name}: not found in {a.datasets}", file=sys.stderr)
            continue
        seeds = a.mit_seeds if name == "mit-killian" else a.seeds
        for setting, options in SETTINGS:
            tag = "defaults" if not options else "gmapping"
            runs = [run(name, f"{name}-{tag}-seed{s}", options, s) for s in seeds]
            groups.append((name, setting, [r for r in runs if r]))
    extra = []
    for i, (name, what, options, bound) in enumerate(EXTRA if a.extra else []):
        if name in a.names:
            r = run(name, f"{name}-extra{i}", options, 0)
            if r:
                extra.append((name, what, bound, r))

    def verdict(value, bound):
        return "" if bound is None else f"≤ {bound:.3f} " + ("✓" if value <= bound else "✗")

    def loops(s):
        lc = s.get("loop_closure", {})
        return lc.get("accepted", 0), lc.get("corrections", 0), lc.get("time_s", {})

    lines = [
        "# Accuracy and time on the benchmark logs",
        "",
        f"Made by `tools/docs/results.py` on {datetime.date.today().isoformat()}, commit `{commit}`"
        + (" (with uncommitted changes)" if dirty else "") + f", on {cpu_model()}, "
        f"{os.cpu_count()} logical CPUs, threads {a.threads or 'all'}. N = {a.particles}. Metric: Kümmerle "
        "et al. (2009) relations, mean translational error of a run; the tables give its mean, median "
        "and worst over seeds. `defaults`: rbpf-slam's parameters, loop closure on; `--preset gmapping`: "
        "GMapping's parameters, no loop closure.",
        "",
        "| log | settings | seeds | mean [m] | median [m] | worst [m] | best [m] | bound (mean) | bound (worst) "
        "| mean time [s] | closures (mean) | upstream GMapping | Cartographer |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, setting, runs in groups:
        if not runs:
            continue
        errs = [r["eval"]["trans_m"]["mean"] for r in runs]
        mean_b, worst_b = BOUNDS.get((name, setting), (None, None))
        seeds = f"{runs[0]['seed']}-{runs[-1]['seed']}" if len(runs) > 1 else str(runs[0]["seed"])
        lines.append(
            f"| {name} | {setting} | {seeds} | {statistics.mean(errs):.4f} | {statistics.median(errs):.4f} "
            f"| {max(errs):.4f} | {min(errs):.4f} | {verdict(statistics.mean(errs), mean_b)} "
            f"| {verdict(max(errs), worst_b)} "
            f"| {statistics.mean(r['summary']['time_s']['total'] for r in runs):.1f} "
            f"| {statistics.mean(loops(r['summary'])[0] for r in runs):.1f} "
            f"| {GMAPPING.get(name, '')} | {CARTOGRAPHER.get(name, '')} |")
    lines += ["", "Every run:", "",
              "| log | settings | seed | relations | trans. error [m] | rot. error [deg] | updates | time [s] "
              "| longest update [ms] | closures accepted | corrections | search [s] | optimise [s] "
              "| peak RSS [MB] |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, setting, runs in groups:
        for r in runs:
            s, ev = r["summary"], r["eval"]
            acc, corr, t = loops(s)
            lines.append(
                f"| {name} | {setting} | {r['seed']} | {ev['matched']}/{ev['relations']} "
                f"| {ev['trans_m']['mean']:.4f} ± {ev['trans_m']['std']:.4f} "
                f"| {ev['rot_deg']['mean']:.3f} ± {ev['rot_deg']['std']:.3f} | {s['filter']['updates']} "
                f"| {s['time_s']['total']:.1f} | {s['update_ms']['max_with_loop_closure']:.0f} | {acc} | {corr} "
                f"| {t.get('search', 0.0):.2f} | {t.get('optimise', 0.0):.2f} "
                f"| {s['memory']['peak_rss_bytes'] / 1e6:.0f} |")
    pictures = []
    for name, setting, runs in groups:
        if name == "mit-killian" and runs and runs[0]["seed"] == 0:
            tag = "defaults" if setting == "defaults" else "gmapping"
            dest = os.path.join(os.path.dirname(a.out), "results", f"mit-killian-{tag}-seed0.png")
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            shutil.copyfile(os.path.join(runs[0]["out"], "map.png"), dest)
            pictures.append((setting, os.path.relpath(dest, os.path.dirname(a.out)),
                             runs[0]["eval"]["trans_m"]["mean"]))
    if pictures:
        lines += ["", "## MIT Killian Court, seed 0", ""]
        for setting, path, err in pictures:
            lines += [f"`{setting}` ({err:.3f} m):", "", f"![MIT Killian Court, {setting}]({path})", ""]
    lines += ["", "Notes:", "",
              "- Trajectory: the best particle's path at every update (after loop closure, the optimised",
              "  path); scans between two updates are placed from both neighbouring updates with odometry",
              "  and blended by time (`core/trajectory/trajectory_interpolation.h`).",
              "- `longest update` is the filter update plus its loop search and optimisation.",
              "- Times are wall-clock on a shared machine: compare ratios from one run only",
              "  (`tools/docs/benchmark.py` for speed-ups)."]
    if extra:
        lines += ["", "## Beyond the two settings", "",
                  "| log | settings | seed | trans. error [m] | bound | N (final) | lowest N | time [s] |",
                  "|---|---|---|---|---|---|---|---|"]
        for name, what, bound, r in extra:
            s, ev = r["summary"], r["eval"]
            changes = s.get("memory_budget", {}).get("particle_changes", [])
            lowest = min([c["to"] for c in changes], default=s["filter"]["particles_final"])
            lines.append(f"| {name} | {what} | {r['seed']} | {ev['trans_m']['mean']:.4f} "
                         f"| {verdict(ev['trans_m']['mean'], bound)} | {s['filter']['particles_final']} "
                         f"| {lowest} | {s['time_s']['total']:.1f} |")
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    write_cost_section(os.path.join(os.path.dirname(a.out), "BENCHMARKS.md"), groups, commit, a.threads)


MARK_BEGIN = "<!-- tools/docs/results.py: loop-closure cost -->"
MARK_END = "<!-- end of tools/docs/results.py's section -->"


def write_cost_section(path, groups, commit, threads):
    """The back-end's cost per log into BENCHMARKS.md, between its markers (replaced on every run)."""
    rows = ["## Loop closure: cost per run (tools/docs/results.py)", "",
            f"From the runs of docs/RESULTS.md (commit `{commit}`, threads {threads or 'all'}, on {cpu_model()}); "
            "means over seeds, and the worst seed for the longest update. The loop work of one update is "
            "bounded by `loop_max_evaluations` point lookups (a search that meets it is `capped`: nothing is "
            "taken from it).", "",
            "| log | settings | seeds | whole run [s] | filter updates [s] | loop search [s] | optimise [s] "
            "| map rebuilds [s] | path refinement [s] | longest update, filter [ms] | longest update with the back-end [ms] "
            "| longest search [ms] | longest optimisation [ms] | searches | capped |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, setting, runs in groups:
        if not runs:
            continue
        ss = [r["summary"] for r in runs]
        lc = [x.get("loop_closure", {}) for x in ss]
        t = [x.get("time_s", {}) for x in lc]
        mean = lambda v: statistics.mean(v) if v else 0.0
        rows.append(
            f"| {name} | {setting} | {runs[0]['seed']}-{runs[-1]['seed']} "
            f"| {mean([x['time_s']['total'] for x in ss]):.1f} | {mean([x['time_s']['updates'] for x in ss]):.1f} "
            f"| {mean([y.get('search', 0.0) for y in t]):.2f} | {mean([y.get('optimise', 0.0) for y in t]):.2f} "
            f"| {mean([y.get('rebuild', 0.0) for y in t]):.2f} "
            f"| {mean([sum(x.get('refinement', {}).get('time_s', {}).values()) for x in ss]):.2f} "
            f"| {max(x['update_ms']['max'] for x in ss):.0f} "
            f"| {max(x['update_ms'].get('max_with_loop_closure', 0.0) for x in ss):.0f} "
            f"| {1e3 * max(y.get('max_search', 0.0) for y in t):.0f} "
            f"| {1e3 * max(y.get('max_optimise', 0.0) for y in t):.0f} "
            f"| {mean([x.get('searches', 0) for x in lc]):.0f} | {mean([x.get('capped', 0) for x in lc]):.1f} |")
    section = MARK_BEGIN + "\n" + "\n".join(rows) + "\n" + MARK_END
    text = open(path).read() if os.path.exists(path) else ""
    if MARK_BEGIN in text and MARK_END in text:
        text = text[:text.index(MARK_BEGIN)] + section + text[text.index(MARK_END) + len(MARK_END):]
    else:
        text = text.rstrip("\n") + ("\n\n" if text else "") + section + "\n"
    with open(path, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
