#!/usr/bin/env python3
"""Instructions per particle update on the boards, counted under qemu-user
(issue #18): the cost figure that machine load does not change.

  tools/docs/armcost.py [--lines 3000] [--particles 30] [--skip-build] [--write]

Builds the armhf (Odroid X2, Cortex-A9) and atom (Eee PC 1015, Atom N550)
presets, cuts the first --lines lines of the Intel log, and maps them at
--threads 1 under the project's emulator line with ../shared/armcost/count.sh
(a TCG plugin counting every executed guest instruction; see its README for
what the count is and is not): with `--preset gmapping` (GMapping's
parameters: the filter alone), with the defaults (loop closure, guard, the
end-of-run path refinement) and, on armhf, the defaults without the refinement, at
N and at N/3 (the cost of one more particle). armhf also gives the
instruction mix and the phases (from the per-function profile). It prints
the tables as markdown; --write puts them into docs/BOARDS.md between the
`armcost` markers. About 4 minutes on the 2-core workplace box.

The X2 time estimate carries one measured rate over: Gouveia et al. (IROS
2014, Table II) give GMapping's scan matching 0.735 s per update on Intel at
N = 30 on one X2 core (0.313 s on four), and GMapping's count on this slice
is 20.12 M instructions per particle update (../shared/armcost/README.md,
upstream openslam_gmapping -O3), about 98% of it matching (their profile):
that fixes instructions per second on an A9 at 1.7 GHz, which is applied to
this build's count. It assumes the same IPC for a similar mix (scalar double
VFP, loads, branches) and ignores memory behaviour: read it as +-50%.
"""

import argparse
import datetime
import gzip
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COUNT = os.path.join(ROOT, "..", "shared", "armcost", "count.sh")
DOC = os.path.join(ROOT, "docs", "BOARDS.md")
BEGIN, END = "<!-- armcost:begin -->", "<!-- armcost:end -->"

GMAPPING_PER_PARTICLE_UPDATE = 20.12e6  # ../shared/armcost/README.md, the same slice and N
GMAPPING_MATCHING_SHARE = 0.98          # Gouveia et al.: scan matching ~98% of GMapping's time
X2_MATCHING_S_1CORE, X2_MATCHING_S_4CORES = 0.735, 0.313  # their Table II, Intel, N = 30

ARMHF = "arm-linux-gnueabihf"

# Function-name patterns (demangled) of each phase, first match wins.
PHASES = [
    # beam_best_d2 holds the scalar path inlined (the SIMD paths stay in their own functions);
    # beam_best_d2_f32 the float NEON path (armhf), window_neon_across its windows across tiles
    ("matching: endpoints and window search",
     r"scalar_all|window_min|window3|search_cells|lanes_all|window_pair|beam_best_d2|window_neon|search_all"),
    ("matching: endpoints (SIMD builds)", r"endpoints_"),
    ("matching: score sums and climb", r"ScanMatcher::|ClimbScorer|score_exp|gaussian_proposal"),
    ("loop search and graph", r"CorrelativeMatcher|ClosureSearch|ClosureGraph|LoopCloser|PoseGraph|Eigen::"),
    ("map update", r"GridMap::|integrate|OccupancyGrid::add_ray|make_scan_points"),
    ("log parsing", r"parse_carmen|Record::|CarmenReader|LineSource|from_chars|strto"),
    ("map output (once)", r"OccupancyGrid::to_image|write_map|png|deflate|crc32|adler"),
]


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, **kw)


def git_commit():
    out = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return out.strip() + (" + uncommitted changes" if dirty else "")


def build(skip):
    if skip:
        return
    run([os.path.join(ROOT, "tools", "install-deps.sh"), "g++-" + ARMHF, "qemu-user"], cwd=ROOT)
    run([os.path.join(ROOT, "tools", "ci", "sysroot.sh"), "armhf"], cwd=ROOT)
    for preset in ("armhf", "atom"):
        run(["cmake", "--preset", preset], cwd=ROOT, stdout=subprocess.DEVNULL)
        run(["cmake", "--build", "--preset", preset, "-j", str(os.cpu_count() or 2), "--target", "rbpf-slam"], cwd=ROOT,
            stdout=subprocess.DEVNULL)


def emulator(board):
    if board == "armhf":
        s = os.path.join(ROOT, "build-sysroot", "armhf")
        libs = ":".join(["/usr/%s/lib" % ARMHF, "%s/lib/%s" % (s, ARMHF), "%s/usr/lib/%s" % (s, ARMHF)])
        return ["qemu-arm", "-L", "/usr/" + ARMHF, "-cpu", "cortex-a9", "-E", "LD_LIBRARY_PATH=" + libs]
    # The Atom N550 is a 64-bit Bonnell: QEMU's N270 (Bonnell, 32-bit) with long mode. The CPU
    # model matters to the count where glibc picks a routine by CPUID (memcpy, memset).
    return ["qemu-x86_64", "-cpu", "n270,+lm"]


# The runs counted: key -> (label, options). "norefine" is the defaults
# without the end-of-run path refinement (work done once, after the last
# update): the per-update work that the X2 estimate is made from.
SETTINGS = {
    "gmapping": ("--preset gmapping", ["--preset", "gmapping"]),
    None: ("defaults", []),
    "norefine": ("defaults, refine_rounds=0", ["--set", "refine_rounds=0"]),
}


def count(board, log, particles, preset, tmp, mode=None):
    """(instructions, updates, counter file text) of one run."""
    out_dir = tempfile.mkdtemp(dir=tmp)
    counts = os.path.join(out_dir, "count.txt")
    binary = os.path.join(ROOT, "build-" + board, "src", "app", "rbpf-slam")
    cmd = [COUNT] + (["--" + mode] if mode else []) + ["--out", counts, "--"] + emulator(board) + [
        binary, "map", log, "--particles", str(particles), "--threads", "1", "--out", out_dir, "--quiet"]
    cmd += SETTINGS[preset][1]
    run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    text = open(counts).read()
    total = int(re.search(r"(?:total )?insns: (\d+)", text).group(1))
    summary = json.load(open(os.path.join(out_dir, "summary.json")))
    return total, summary["filter"]["updates"], text


def phases(profile_text):
    rows = re.findall(r"^\s*(\d+)\s+[\d.]+%\s+(\S+)$", profile_text, re.M)
    names = run(["c++filt"], input="\n".join(n for _, n in rows), capture_output=True, text=True).stdout.splitlines()
    by_phase = {}
    for (n, _), name in zip(rows, names):
        phase = next((p for p, pattern in PHASES if re.search(pattern, name)), None)
        if phase is None:
            phase = "shared libraries (libc, libm, libgomp, zlib)" if name.startswith("?@") else "other"
        by_phase[phase] = by_phase.get(phase, 0) + int(n)
    return by_phase


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--lines", type=int, default=3000)
    p.add_argument("--particles", type=int, default=30)
    p.add_argument("--datasets", default=os.environ.get("RBPF_DATASETS") or os.path.join(ROOT, "..", "shared", "datasets"))
    p.add_argument("--skip-build", action="store_true", help="use build-armhf and build-atom as they are")
    p.add_argument("--write", action="store_true", help="put the tables into docs/BOARDS.md")
    args = p.parse_args()
    source = os.path.join(args.datasets, "intel.clf.gz")
    if not os.path.exists(source):
        sys.exit("armcost: %s not found (--datasets DIR)" % source)
    if not os.path.exists(COUNT):
        sys.exit("armcost: %s not found" % COUNT)
    build(args.skip_build)
    n, small = args.particles, max(1, args.particles // 3)
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "slice.clf")
        with gzip.open(source, "rt") as f, open(log, "w") as out:
            for i, line in enumerate(f):
                if i >= args.lines:
                    break
                out.write(line)
        results, mix, profile = {}, None, None
        for board in ("armhf", "atom"):
            for preset in ("gmapping", None) + (("norefine",) if board == "armhf" else ()):
                total, updates, text = count(board, log, n, preset, tmp, "mix" if board == "armhf" else None)
                small_total, small_updates, _ = count(board, log, small, preset, tmp)
                results[(board, preset)] = (total, updates, small_total, small_updates)
                if board == "armhf" and preset is None:
                    mix = text
                print("armcost: %s %s: %d instructions, %d updates" % (board, SETTINGS[preset][0], total, updates),
                      file=sys.stderr)
        profile = phases(count("armhf", log, n, None, tmp, "profile")[2])

    lines = []
    w = lines.append
    w("Counted by `tools/docs/armcost.py` on %s, commit `%s`: the first %d lines of the Intel log, `--threads 1`, "
      "under `qemu-arm -cpu cortex-a9` (armhf) and `qemu-x86_64 -cpu n270,+lm` (atom: a Bonnell with long mode), with "
      "`../shared/armcost/count.sh`. Per particle update: instructions / (updates x N); marginal: the "
      "difference between N = %d and N = %d runs per update and extra particle. GMapping: upstream "
      "openslam_gmapping on armhf, the same slice and N (`../shared/armcost/README.md`; 6.03 M for "
      "rbpf-slam at `79ff2cc`)." % (datetime.date.today().isoformat(), git_commit(), args.lines, n, small))
    w("")
    w("| build | settings | instructions | updates | per particle update | marginal per particle | GMapping / this |")
    w("|---|---|---:|---:|---:|---:|---:|")
    for (board, preset), (total, updates, small_total, small_updates) in results.items():
        per = total / (updates * n)
        marginal = (total / updates - small_total / small_updates) / (n - small)
        ratio = "%.2fx" % (GMAPPING_PER_PARTICLE_UPDATE / per) if board == "armhf" else ""
        w("| %s | %s | %.2f G | %d | %.2f M | %.2f M | %s |" % (board, SETTINGS[preset][0],
                                                             total / 1e9, updates, per / 1e6, marginal / 1e6, ratio))
    w("| armhf | upstream GMapping | 30.78 G | 51 | 20.12 M | | 1x |")
    w("")
    classes = dict(re.findall(r"^(\w+): (\d+)$", mix, re.M))
    mix_total = int(classes["insns"])
    w("armhf instruction mix (defaults): " + ", ".join(
        "%s %.1f%%" % (c, 100.0 * int(classes[c]) / mix_total)
        for c in ("vfp_f64", "vfp_f32", "neon", "vfp_divsqrt", "vfp_other", "ldst", "branch", "int_other") if c in classes) + ".")
    w("")
    prof_total = sum(profile.values())
    w("| armhf phase (defaults, from the per-function profile) | share |")
    w("|---|---:|")
    for phase, v in sorted(profile.items(), key=lambda kv: -kv[1]):
        w("| %s | %.1f%% |" % (phase, 100.0 * v / prof_total))
    w("")
    rate = GMAPPING_MATCHING_SHARE * GMAPPING_PER_PARTICLE_UPDATE * 30 / X2_MATCHING_S_1CORE
    speedup4 = X2_MATCHING_S_1CORE / X2_MATCHING_S_4CORES
    total, updates, _, _ = results[("armhf", "norefine")]
    refine_total = results[("armhf", None)][0] - total
    per_update_s = total / updates * (30.0 / n) / rate
    w("The defaults' path refinement (`refine_rounds`: one climb per update per round, once, after the last "
      "update) costs %.2f G of their count here (%.0f ms on the X2 at the rate below, once per run): the rows "
      "without it are the work per update." % (refine_total / 1e9, 1e3 * refine_total / rate))
    w("")
    w("Estimated on the Odroid X2 (N = 30): GMapping's matching, 0.98 x 20.12 M x 30 instructions in 0.735 s "
      "(Gouveia et al., Table II), runs at %.2f G instructions/s on one A9 core (IPC %.2f at 1.7 GHz). At that "
      "rate this build's %.0f M instructions per update (defaults, refine_rounds=0) take **%.0f ms on one core**, and %.0f ms on "
      "four with the paper's four-core scaling (%.2fx), against GMapping's %.0f ms and %.0f ms. Uncertain by "
      "+-50%%: the IPC is carried over, not measured, and the count ignores cache misses and the cost of VFP "
      "double operations (%.0f%% of the mix)."
      % (rate / 1e9, rate / 1.7e9, total / updates / 1e6, 1e3 * per_update_s, 1e3 * per_update_s / speedup4,
         speedup4, 1e3 * X2_MATCHING_S_1CORE / GMAPPING_MATCHING_SHARE,
         1e3 * X2_MATCHING_S_4CORES / GMAPPING_MATCHING_SHARE, 100.0 * int(classes["vfp_f64"]) / mix_total))
    w("The Atom count has no measured rate to turn it into time (no GMapping timing on the N550 at this "
      "slice); it compares builds only.")
    text = "\n".join(lines)
    print(text)
    if args.write:
        doc = open(DOC).read()
        if BEGIN not in doc:
            sys.exit("armcost: no %s marker in %s" % (BEGIN, DOC))
        a, b = doc.index(BEGIN) + len(BEGIN), doc.index(END)
        open(DOC, "w").write(doc[:a] + "\n" + text + "\n" + doc[b:])
        print("armcost: wrote %s" % DOC, file=sys.stderr)


if __name__ == "__main__":
    main()
