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
bound) are made with --extra.

--robustness logs|sim|all makes the robustness matrix instead (hours: not in
CI) and replaces only its sections at the end of the page (a run of the main
tables keeps them): "logs", the logs at N = 10, 30, 100 and 300 (300 under
--memory-budget 1GiB), seeds --seeds (MIT at N = 30: --mit-seeds); "sim", the
simulated worlds (office, corridor-rooms) under each odometry fault at two
levels and without odometry, seeds --seeds (the world's noise and the
filter's), each cell against the same world without faults and the issue's
bound (1.5x; without odometry 2x). Every run is kept under WORK/robustness
with a run.json naming the binary (its hash) and the options: a run whose
outputs are there for the same binary and options is not made again (--fresh
makes them all anew), so an interrupted matrix resumes where it stopped and
the parts can be run one at a time. The thread count is not part of a run's
identity (results are the same at any count): --jobs runs that many at once,
each at --threads (default: the CPUs shared among the jobs). A section made
from fewer seeds, logs, worlds, faults, particle counts or a shorter
--sim-duration than the matrix says so at its top (partial). Usage:
    tools/docs/results.py [--datasets DIR] [--particles 30] [--threads 0] [--seeds 0-4]
                     [--mit-seeds 0-9] [--out docs/RESULTS.md] [--work out/results]
                     [--extra] [--quick] [NAME ...]
    tools/docs/results.py --robustness logs|sim|all [--jobs J] [--threads T] [--quick]
                     [--robust-particles 10,30,100,300] [--worlds office,corridor-rooms]
                     [--faults none,latency,...] [--sim-duration S] [--fresh] [NAME ...]
"""
import argparse
import concurrent.futures
import datetime
import hashlib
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

# The robustness matrix (--robustness). Logs: every N at the defaults, N = 300
# under a 1 GiB budget (which may lower it; the table gives the lowest N).
ROBUST_N = [10, 30, 100, 300]
ROBUST_N_OPTIONS = {300: ["--memory-budget", "1GiB"]}
# The robustness issue's bounds on the logs: at N = 30 each mean within 0.002 m
# of its mean before that work (below: these plus 0.002) and MIT's worst seed
# <= 0.06 m; MIT at N = 100 mean <= 0.05 m, worst <= 0.08 m; and for every
# log the mean at N = 100 at most 0.003 m above the one at N = 30.
N30_BEFORE = {"intel": 0.0243, "aces": 0.0447, "mit-killian": 0.0423}
N30_ROOM_M = 0.002
ROBUST_BOUNDS = {("mit-killian", 30): (None, 0.06), ("mit-killian", 100): (0.05, 0.08)}
N100_OVER_N30_M = 0.003
# Simulated worlds and their durations: the office's default (two laps); a
# corridor-rooms lap takes ~514 s, so 600 s closes it and drives on.
SIM_WORLDS = [("office", 300.0), ("corridor-rooms", 600.0)]
# Each fault at two levels (the larger is the one the issue bounds; the
# smaller is half of it) and no odometry: (fault, tag, level, `simulate`
# options, bound on the cell's mean as a multiple of the fault-free world's).
SIM_FAULTS = [
    ("none", "none", "", [], None),
    ("latency", "latency+0.15", "+0.15 s (lags)", ["--odom-latency", "0.15"], 1.5),
    ("latency", "latency-0.15", "-0.15 s (ahead)", ["--odom-latency", "-0.15"], 1.5),
    ("latency", "latency+0.075", "+0.075 s (lags)", ["--odom-latency", "0.075"], 1.5),
    ("latency", "latency-0.075", "-0.075 s (ahead)", ["--odom-latency", "-0.075"], 1.5),
    ("turn-loss", "turn-loss0.3", "up to 30 % of every fast turn", ["--turn-loss-fraction", "0.3"], 1.5),
    ("turn-loss", "turn-loss0.15", "up to 15 % of every fast turn", ["--turn-loss-fraction", "0.15"], 1.5),
    ("slips", "slips2x0.2", "2 / min, 0.2 m", ["--slip-rate", "2", "--slip-m", "0.2"], 1.5),
    ("slips", "slips1x0.1", "1 / min, 0.1 m", ["--slip-rate", "1", "--slip-m", "0.1"], 1.5),
    ("heading-bias", "bias0.002", "0.002 rad/m", ["--odom-rot-bias", "0.002"], 1.5),
    ("heading-bias", "bias0.001", "0.001 rad/m", ["--odom-rot-bias", "0.001"], 1.5),
    ("odom-none", "odom-none", "no odometry", ["--odom", "none"], 2.0),
]
SIM_FAULT_NAMES = list(dict.fromkeys(f[0] for f in SIM_FAULTS))
ROBUST_PARTS = ["logs", "sim"]


def sh(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def seed_range(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def int_list(text):
    return [int(x) for x in text.split(",") if x]


def name_list(text):
    return [x for x in text.split(",") if x]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("names", nargs="*", default=DEFAULT_DATASETS)
    ap.add_argument("--datasets", default=os.environ.get("RBPF_DATASETS",
                                                         os.path.join(ROOT, "..", "shared", "datasets")))
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "src", "app", "rbpf-slam"))
    ap.add_argument("--particles", type=int, default=30)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--seeds", type=seed_range, default=None, help="e.g. 0-4 (default 0-4; --quick 0-1)")
    ap.add_argument("--mit-seeds", type=seed_range, default=None, help="e.g. 0-9 (default 0-9; --quick 0-1)")
    ap.add_argument("--quick", action="store_true", help="fewer seeds: 0-1 wherever --seeds / --mit-seeds are not given")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "RESULTS.md"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out", "results"))
    ap.add_argument("--extra", action="store_true", help="also the runs beyond the two settings")
    ap.add_argument("--robustness", choices=ROBUST_PARTS + ["all"],
                    help="make the robustness matrix's part (or both) instead of the main tables")
    ap.add_argument("--jobs", type=int, default=0,
                    help="--robustness: runs at once (default: the CPUs over --threads, or all CPUs)")
    ap.add_argument("--robust-particles", type=int_list, default=ROBUST_N, help="--robustness logs: e.g. 10,30,100,300")
    ap.add_argument("--worlds", type=name_list, default=[w for w, _ in SIM_WORLDS],
                    help="--robustness sim: e.g. office,corridor-rooms")
    ap.add_argument("--faults", type=name_list, default=SIM_FAULT_NAMES,
                    help="--robustness sim: among " + ",".join(SIM_FAULT_NAMES))
    ap.add_argument("--sim-duration", type=float, default=None,
                    help="--robustness sim: seconds of every simulated run (default: each world's, "
                    + ", ".join(f"{w} {d:g}" for w, d in SIM_WORLDS) + ")")
    ap.add_argument("--fresh", action="store_true", help="--robustness: make every run anew, cached or not")
    a = ap.parse_args()
    if a.seeds is None:
        a.seeds = seed_range("0-1" if a.quick else "0-4")
    if a.mit_seeds is None:
        a.mit_seeds = seed_range("0-1" if a.quick else "0-9")
    if a.robustness:
        sys.exit(robustness(a))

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
    kept = robust_sections(open(a.out).read() if os.path.exists(a.out) else "")
    with open(a.out, "w") as f:
        f.write(with_robust_sections("\n".join(lines) + "\n", kept))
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


# ---------------------------------------------------------------------------
# The robustness matrix (--robustness): off the tuned point.

def robust_marks(part):
    return (f"<!-- tools/docs/results.py: robustness, {part} -->",
            f"<!-- end of tools/docs/results.py's robustness, {part} -->")


def robust_sections(text):
    """The robustness sections of a page, by part (those it has)."""
    found = {}
    for part in ROBUST_PARTS:
        begin, end = robust_marks(part)
        if begin in text and end in text[text.index(begin):]:
            i = text.index(begin)
            found[part] = text[i:text.index(end, i) + len(end)]
    return found


def with_robust_sections(text, sections):
    """The page `text` without its robustness sections, then `sections` at its end in ROBUST_PARTS order."""
    for part in ROBUST_PARTS:
        begin, end = robust_marks(part)
        if begin in text and end in text[text.index(begin):]:
            i = text.index(begin)
            text = text[:i] + text[text.index(end, i) + len(end):]
    text = text.rstrip("\n")
    for part in ROBUST_PARTS:
        if part in sections:
            text += ("\n\n" if text else "") + sections[part]
    return text + "\n"


def bound_mark(value, bound, fmt="{:.3f}", prefix="≤ "):
    return "" if bound is None else prefix + fmt.format(bound) + (" ✓" if value <= bound else " ✗")


def file_hash(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()[:16]


def robust_run(a, binary_hash, threads, job):
    """One run of the matrix: `simulate` (for a simulated world), `map`, `eval --json`, into job["out"].
    Reused as it is when its run.json names the same binary and options and its outputs are there
    (run.json is written last, so an interrupted run is made again). Returns the run's record, with
    "error" (and no run.json written) when a step failed."""
    out = job["out"]
    log_id = [job["log"], os.path.getsize(job["log"])] if job.get("log") else None
    key = {"binary": binary_hash, "simulate": job.get("simulate"), "log": log_id, "map": job["map"]}
    record_path = os.path.join(out, "run.json")
    names = ("summary.json", "eval.json", "trajectory.txt")
    if not a.fresh and os.path.exists(record_path) and all(os.path.exists(os.path.join(out, n)) for n in names):
        with open(record_path) as f:
            record = json.load(f)
        if record.get("key") == key:
            return dict(job, summary=json.load(open(os.path.join(out, "summary.json"))),
                        eval=json.load(open(os.path.join(out, "eval.json"))), cached=True)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)

    def step(cmd):
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            tail = (p.stderr.strip() or p.stdout.strip()).splitlines()[-3:]
            raise RuntimeError(f"{os.path.basename(cmd[0])} {cmd[1]} exited {p.returncode}: " + " / ".join(tail))

    try:
        if job.get("simulate") is not None:
            log = os.path.join(out, "sim", job["world"] + ".clf")
            rel = os.path.join(out, "sim", job["world"] + ".relations")
            step([a.bin, "simulate", "--out", log] + job["simulate"])
        else:
            log, rel = job["log"], job["relations"]
        step([a.bin, "map", log, "--out", out, "--quiet", "--threads", str(threads)] + job["map"])
        step([a.bin, "eval", "--relations", rel, os.path.join(out, "trajectory.txt"),
              "--json", os.path.join(out, "eval.json")])
    except RuntimeError as e:
        return dict(job, error=str(e), cached=False)
    if job.get("simulate") is not None:
        os.remove(log)  # regenerated byte for byte from run.json's options when wanted
    with open(record_path, "w") as f:
        json.dump({"key": key, "threads": threads}, f, indent=1)
    return dict(job, summary=json.load(open(os.path.join(out, "summary.json"))),
                eval=json.load(open(os.path.join(out, "eval.json"))), cached=False)


def robust_jobs_logs(a):
    jobs, missing = [], []
    for name in a.names:
        log = os.path.join(a.datasets, name + ".clf.gz")
        rel = os.path.join(a.datasets, name + ".relations")
        if not (os.path.exists(log) and os.path.exists(rel)):
            missing.append(name)
            print(f"skipping {name}: not found in {a.datasets}", file=sys.stderr)
            continue
        for n in a.robust_particles:
            seeds = a.mit_seeds if (name == "mit-killian" and n == 30) else a.seeds
            for seed in seeds:
                jobs.append({"part": "logs", "name": name, "n": n, "seed": seed, "log": os.path.abspath(log),
                             "relations": rel, "cost": n * os.path.getsize(log),
                             "out": os.path.join(a.work, "robustness", "logs", f"{name}-n{n}-seed{seed}"),
                             "map": ["--particles", str(n), "--seed", str(seed)] + ROBUST_N_OPTIONS.get(n, [])})
    return jobs, missing


def robust_jobs_sim(a):
    jobs = []
    durations = dict(SIM_WORLDS)
    for world in a.worlds:
        if world not in durations:
            raise SystemExit(f"--worlds: unknown world '{world}' (the matrix's: {', '.join(durations)})")
        duration = a.sim_duration if a.sim_duration is not None else durations[world]
        for fault, tag, level, options, bound in SIM_FAULTS:
            if fault not in a.faults:
                continue
            for seed in a.seeds:
                sim = ["--world", world, "--duration", f"{duration:g}", "--seed", str(seed)] + options
                jobs.append({"part": "sim", "world": world, "fault": fault, "tag": tag, "level": level,
                             "options": options, "bound": bound, "seed": seed, "duration": duration,
                             "cost": duration * a.particles, "simulate": sim,
                             "out": os.path.join(a.work, "robustness", "sim", f"{world}-{tag}-seed{seed}"),
                             "map": ["--particles", str(a.particles), "--seed", str(seed)]})
    return jobs


def stats_cells(runs):
    """mean, median, worst, best of the runs' errors (those that ran)."""
    errs = [r["eval"]["trans_m"]["mean"] for r in runs if "eval" in r]
    if not errs:
        return None
    return statistics.mean(errs), statistics.median(errs), max(errs), min(errs)


def seeds_text(runs):
    seeds = [r["seed"] for r in runs]
    contiguous = seeds == list(range(seeds[0], seeds[-1] + 1))
    return (f"{seeds[0]}-{seeds[-1]}" if contiguous else ",".join(map(str, seeds))) if len(seeds) > 1 else str(seeds[0])


def lowest_particles(s):
    changes = s.get("memory_budget", {}).get("particle_changes", [])
    return min([c["to"] for c in changes] + [s["filter"]["particles_final"]])


def robust_header(a, commit, dirty, threads, jobs, partial):
    text = (f"Made by `tools/docs/results.py --robustness` on {datetime.date.today().isoformat()}, commit "
            f"`{commit}`" + (" (with uncommitted changes)" if dirty else "") + f", on {cpu_model()}, "
            f"{os.cpu_count()} logical CPUs, {jobs} run(s) at once at {threads} thread(s) each (times are "
            "wall-clock under that load). Metric: Kümmerle et al. (2009) relations, mean translational "
            "error of a run; mean, median and worst over seeds.")
    lines = [text, ""]
    if partial:
        lines += ["**Partial: not the whole matrix** (" + "; ".join(partial) + ").", ""]
    return lines


def robust_logs_section(a, results, missing, head):
    partial = []
    if a.robust_particles != ROBUST_N:
        partial.append(f"N = {', '.join(map(str, a.robust_particles))} only")
    if a.seeds != list(range(5)):
        partial.append(f"seeds {seeds_text([{'seed': s} for s in a.seeds])} (the matrix: 0-4)")
    if a.mit_seeds != list(range(10)) and "mit-killian" in a.names and 30 in a.robust_particles:
        partial.append(f"MIT at N = 30 seeds {seeds_text([{'seed': s} for s in a.mit_seeds])} (the matrix: 0-9)")
    absent = [n for n in DEFAULT_DATASETS if n not in a.names or n in missing]
    if absent:
        partial.append("without " + ", ".join(absent))
    begin, end = robust_marks("logs")
    lines = [begin, "## Robustness: the logs at N = 10, 30, 100 and 300", ""] + head(partial) + [
        "The defaults at every N (loop closure on); N = 300 under `--memory-budget 1GiB`, which may lower "
        "N during the run (`lowest N`). Bounds: at N = 30 each mean within "
        f"{N30_ROOM_M} m of its mean before the robustness work (" +
        ", ".join(f"{k} {v}" for k, v in N30_BEFORE.items()) + " m; only the upper side is marked) and MIT's "
        "worst ≤ 0.06 m; MIT at N = 100 mean ≤ 0.05 m, worst ≤ 0.08 m; every log's mean at N = 100 at most "
        f"{N100_OVER_N30_M} m above its mean at N = 30.", "",
        "| log | N | seeds | mean [m] | median [m] | worst [m] | best [m] | bound (mean) | bound (worst) "
        "| mean − mean at N = 30 [m] | mean time [s] | lowest N | unmatched (mean) | failed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    cells = {}
    for r in results:
        cells.setdefault((r["name"], r["n"]), []).append(r)
    at30 = {name: stats_cells(runs) for (name, n), runs in cells.items() if n == 30}
    for (name, n), runs in cells.items():
        ok = [r for r in runs if "eval" in r]
        failed = len(runs) - len(ok)
        st = stats_cells(runs)
        label = f"{n} (1 GiB)" if n in ROBUST_N_OPTIONS else str(n)
        if st is None:
            lines.append(f"| {name} | {label} | {seeds_text(runs)} | failed | | | | | | | | | | {failed} |")
            continue
        mean, median, worst, best = st
        mean_b, worst_b = ROBUST_BOUNDS.get((name, n), (None, None))
        if n == 30 and name in N30_BEFORE:
            mean_b = N30_BEFORE[name] + N30_ROOM_M
        diff = ""
        if n != 30 and at30.get(name):
            d = mean - at30[name][0]
            diff = f"{d:+.4f}" + (" " + bound_mark(d, N100_OVER_N30_M, "{:+.3f}") if n == 100 else "")
        lines.append(
            f"| {name} | {label} | {seeds_text(runs)} | {mean:.4f} | {median:.4f} | {worst:.4f} | {best:.4f} "
            f"| {bound_mark(mean, mean_b, '{:.4f}')} | {bound_mark(worst, worst_b)} | {diff} "
            f"| {statistics.mean(r['summary']['time_s']['total'] for r in ok):.1f} "
            f"| {min(lowest_particles(r['summary']) for r in ok)} "
            f"| {statistics.mean(r['summary']['filter'].get('unmatched', 0) for r in ok):.1f} | {failed or ''} |")
    lines += ["", "<details><summary>Every run</summary>", "",
              "| log | N | seed | relations | trans. error [m] | rot. error [deg] | updates | time [s] "
              "| lowest N | unmatched | closures accepted | peak RSS [MB] |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(robust_run_row([r["name"], str(r["n"]), str(r["seed"])], r))
    lines += ["", "</details>", end]
    return "\n".join(lines)


def robust_run_row(first, r):
    if "eval" not in r:
        return "| " + " | ".join(first) + f" | failed: {r['error']} | | | | | | | | |"
    s, ev = r["summary"], r["eval"]
    return ("| " + " | ".join(first) + f" | {ev['matched']}/{ev['relations']} "
            f"| {ev['trans_m']['mean']:.4f} ± {ev['trans_m']['std']:.4f} "
            f"| {ev['rot_deg']['mean']:.3f} ± {ev['rot_deg']['std']:.3f} | {s['filter']['updates']} "
            f"| {s['time_s']['total']:.1f} | {lowest_particles(s)} | {s['filter'].get('unmatched', 0)} "
            f"| {s.get('loop_closure', {}).get('accepted', 0)} | {s['memory']['peak_rss_bytes'] / 1e6:.0f} |")


def robust_sim_section(a, results, head):
    partial = []
    if a.worlds != [w for w, _ in SIM_WORLDS]:
        partial.append("worlds " + ", ".join(a.worlds))
    if a.faults != SIM_FAULT_NAMES:
        partial.append("faults " + ", ".join(f for f in SIM_FAULT_NAMES if f in a.faults))
    if a.seeds != list(range(5)):
        partial.append(f"seeds {seeds_text([{'seed': s} for s in a.seeds])} (the matrix: 0-4)")
    if a.sim_duration is not None:
        partial.append(f"{a.sim_duration:g} s runs (the matrix: " +
                       ", ".join(f"{w} {d:g} s" for w, d in SIM_WORLDS) + ")")
    if a.particles != 30:
        partial.append(f"N = {a.particles} (the matrix: 30)")
    begin, end = robust_marks("sim")
    lines = [begin, "## Robustness: simulated worlds under odometry faults", ""] + head(partial) + [
        f"`rbpf-slam simulate --world W --duration D --seed S` with the fault's options, then `map --seed S` "
        f"at the defaults (N = {a.particles}) and `eval` against the simulator's relations; durations "
        + ", ".join(f"{w} {d:g} s" for w, d in SIM_WORLDS) + " unless stated above. `vs fault-free`: the "
        "cell's mean over the same world's mean without faults. Bound: within 1.5x of it for each fault, "
        "2x without odometry (the issue checks each fault at its larger level; the smaller level is marked "
        "against the same bound).", "",
        "| world | fault | level | `simulate` options | seeds | mean [m] | median [m] | worst [m] "
        "| vs fault-free | bound | mean time [s] | updates (mean) | failed |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    cells = {}
    for r in results:
        cells.setdefault((r["world"], r["tag"]), []).append(r)
    for (world, tag), runs in cells.items():
        r0 = runs[0]
        ok = [r for r in runs if "eval" in r]
        failed = len(runs) - len(ok)
        st = stats_cells(runs)
        opts = "`" + " ".join(r0["options"]) + "`" if r0["options"] else ""
        first = f"| {world} | {r0['fault']} | {r0['level']} | {opts} | {seeds_text(runs)} "
        if st is None:
            lines.append(first + f"| failed | | | | {'✗' if r0['bound'] else ''} | | | {failed} |")
            continue
        mean, median, worst, _ = st
        free = stats_cells(cells.get((world, "none"), []))
        ratio, mark = "", ""
        if free and free[0] > 0:
            ratio = mean / free[0]
            mark = bound_mark(ratio, r0["bound"], "{:g}x")
            ratio = f"{ratio:.2f}x"
        if failed and r0["bound"]:
            mark = f"≤ {r0['bound']:g}x ✗ (runs failed)"
        lines.append(first + f"| {mean:.4f} | {median:.4f} | {worst:.4f} | {ratio} | {mark} "
                     f"| {statistics.mean(r['summary']['time_s']['total'] for r in ok):.1f} "
                     f"| {statistics.mean(r['summary']['filter']['updates'] for r in ok):.0f} | {failed or ''} |")
    lines += ["", "<details><summary>Every run</summary>", "",
              "| world | fault | level | seed | relations | trans. error [m] | rot. error [deg] | updates "
              "| time [s] | lowest N | unmatched | closures accepted | peak RSS [MB] |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(robust_run_row([r["world"], r["fault"], r["level"], str(r["seed"])], r))
    lines += ["", "</details>", end]
    return "\n".join(lines)


def robustness(a):
    """--robustness: the matrix's parts, each replacing its section of a.out. Returns the exit status."""
    if not os.path.exists(a.bin):
        raise SystemExit(f"no binary {a.bin}")
    unknown = [f for f in a.faults if f not in SIM_FAULT_NAMES]
    if unknown:
        raise SystemExit(f"--faults: unknown {', '.join(unknown)} (known: {', '.join(SIM_FAULT_NAMES)})")
    parts = ROBUST_PARTS if a.robustness == "all" else [a.robustness]
    cpus = os.cpu_count() or 1
    jobs_at_once = a.jobs if a.jobs > 0 else (max(1, cpus // a.threads) if a.threads > 0 else cpus)
    threads = a.threads if a.threads > 0 else max(1, cpus // jobs_at_once)
    commit = sh(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"]).strip()
    dirty = sh(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"]).strip()
    binary_hash = file_hash(a.bin)
    jobs, missing = [], []
    if "logs" in parts:
        jobs, missing = robust_jobs_logs(a)
    if "sim" in parts:
        jobs += robust_jobs_sim(a)
    # The longest first, so that the last ones to finish are short.
    order = sorted(range(len(jobs)), key=lambda i: -jobs[i]["cost"])
    results = [None] * len(jobs)
    done = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs_at_once) as pool:
        futures = {pool.submit(robust_run, a, binary_hash, threads, jobs[i]): i for i in order}
        for fut in concurrent.futures.as_completed(futures):
            i = futures[fut]
            results[i] = fut.result()
            done += 1
            r = results[i]
            what = "error: " + r["error"] if "error" in r else (
                ("cached " if r["cached"] else "") + f"{r['eval']['trans_m']['mean']:.4f} m")
            print(f"[{done}/{len(jobs)}] {os.path.basename(r['out'])}: {what}", file=sys.stderr)
    head = lambda partial: robust_header(a, commit, dirty, threads, jobs_at_once, partial)
    sections = robust_sections(open(a.out).read() if os.path.exists(a.out) else "")
    if "logs" in parts:
        sections["logs"] = robust_logs_section(a, [r for r in results if r["part"] == "logs"], missing, head)
    if "sim" in parts:
        sections["sim"] = robust_sim_section(a, [r for r in results if r["part"] == "sim"], head)
    old = open(a.out).read() if os.path.exists(a.out) else ""
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out, "w") as f:
        f.write(with_robust_sections(old, sections))
    for part in parts:
        print(sections[part])
    failed = [r for r in results if "error" in r]
    for r in failed:
        print(f"failed: {os.path.basename(r['out'])}: {r['error']}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    main()
