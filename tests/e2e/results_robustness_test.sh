#!/usr/bin/env bash
# tools/docs/results.py --robustness on tiny runs: the logs part (a simulated
# log under MIT Killian's name: its own N = 30 seeds and its bounds) and the
# sim part (office under a fault and without odometry); every cell is the
# mean, median and worst of its runs' evals, each fault cell its ratio to the
# fault-free cell and the bound marked; a section made from fewer runs than
# the matrix says it is partial; a second run reuses every run, --fresh or
# other options make them anew; a failed run is reported, not fatal to the
# rest; the main tables keep the robustness sections and the page's text.
# Usage: results_robustness_test.sh PATH/TO/rbpf-slam PATH/TO/tools/docs/results.py
set -u
bin=$1
tool=$2
. "$(dirname "$0")/check.sh"
mkdir -p "$tmp/data"
"$bin" simulate --out "$tmp/sim/office.clf" --duration 20 > /dev/null 2>&1
check "simulate exits 0" test $? -eq 0
gzip -c "$tmp/sim/office.clf" > "$tmp/data/mit-killian.clf.gz"
cp "$tmp/sim/office.relations" "$tmp/data/mit-killian.relations"
printf '# Results\n\nthe page text\n' > "$tmp/R.md"
work=$tmp/work
common=(--bin "$bin" --out "$tmp/R.md" --work "$work" --jobs 2 --threads 1)

# cell_stats DIR...: "mean | median | worst" of the runs' eval.json, as the table prints them.
cell_stats() {
  python3 - "$@" <<'EOF'
import json, statistics, sys
v = [json.load(open(d + "/eval.json"))["trans_m"]["mean"] for d in sys.argv[1:]]
print(f"{statistics.mean(v):.4f} | {statistics.median(v):.4f} | {max(v):.4f}")
EOF
}
# cell_mean DIR...: the mean of the runs' errors, unrounded.
cell_mean() {
  python3 -c "import json, statistics, sys; print(statistics.mean(json.load(open(d + '/eval.json'))['trans_m']['mean'] for d in sys.argv[1:]))" "$@"
}

# --- The logs: N = 10, 30 and 100, MIT's N = 30 at its own seeds.
python3 "$tool" --robustness logs --datasets "$tmp/data" --robust-particles 10,30,100 --seeds 0 --mit-seeds 0-1 \
  "${common[@]}" mit-killian > /dev/null 2> "$tmp/err.txt"
check "--robustness logs exits 0" test $? -eq 0
cat "$tmp/R.md"
L=$work/robustness/logs
check "the runs are kept, one folder each" test -s "$L/mit-killian-n10-seed0/run.json" -a -s "$L/mit-killian-n30-seed1/eval.json"
check "N = 30 runs MIT's seeds, the others --seeds" test ! -e "$L/mit-killian-n10-seed1" -a ! -e "$L/mit-killian-n100-seed1"
s30=$(cell_stats "$L/mit-killian-n30-seed0" "$L/mit-killian-n30-seed1")
check "the N = 30 cell: mean, median, worst of its seeds ($s30)" grep -q "^| mit-killian | 30 | 0-1 | $s30 |" "$tmp/R.md"
check "its bounds (the mean before + 0.002, the worst)" \
  grep -q "^| mit-killian | 30 | 0-1 | $s30 | [0-9.]* | ≤ 0.0443 [✓✗] | ≤ 0.060 [✓✗] |" "$tmp/R.md"
diff=$(python3 -c "print(f'{$(cell_mean "$L/mit-killian-n100-seed0") - $(cell_mean "$L/mit-killian-n30-seed0" "$L/mit-killian-n30-seed1"):+.4f}')")
check "N = 100 against N = 30 ($diff), bounded" \
  grep -q "^| mit-killian | 100 | 0 | .* | ≤ 0.0500 [✓✗] | ≤ 0.080 [✓✗] | $diff ≤ +0.003 [✓✗] |" "$tmp/R.md"
check "labelled partial, naming what is missing" grep -q '^\*\*Partial: not the whole matrix\*\* (N = 10, 30, 100 only; seeds 0 (the matrix: 0-4); MIT at N = 30 seeds 0-1 (the matrix: 0-9); without intel, aces)' "$tmp/R.md"
check "every run in its own row" test "$(grep -c '^| mit-killian | [0-9]* | [01] | [0-9]*/[0-9]* |' "$tmp/R.md")" -eq 4
check "the page's text is kept" grep -q '^the page text$' "$tmp/R.md"

# --- The sim part: office, fault-free, heading bias, no odometry.
sim_args=(--robustness sim --worlds office --faults none,heading-bias,odom-none --seeds 0-1 --sim-duration 20 --particles 8)
python3 "$tool" "${sim_args[@]}" "${common[@]}" > /dev/null 2> "$tmp/err.txt"
check "--robustness sim exits 0" test $? -eq 0
cat "$tmp/R.md"
S=$work/robustness/sim
free=$(cell_mean "$S/office-none-seed0" "$S/office-none-seed1")
check "the fault-free cell ($free), ratio 1" \
  grep -q "^| office | none |  |  | 0-1 | $(cell_stats "$S/office-none-seed0" "$S/office-none-seed1") | 1.00x |  |" "$tmp/R.md"
for tag in bias0.002 bias0.001 odom-none; do
  mean=$(cell_mean "$S/office-$tag-seed0" "$S/office-$tag-seed1")
  bound=$([ $tag = odom-none ] && echo 2 || echo 1.5)
  expect=$(python3 -c "r = $mean / $free; print(f'{r:.2f}x | ≤ ${bound}x ' + ('✓' if r <= $bound else '✗'))")
  check "$tag: ratio to the fault-free cell and its bound ($expect)" \
    grep -q "^| office | [a-z-]* | [^|]* | [^|]* | 0-1 | $(cell_stats "$S/office-$tag-seed0" "$S/office-$tag-seed1") | $expect |" "$tmp/R.md"
done
check "the simulate options are in the row" grep -q '^| office | heading-bias | 0.002 rad/m | `--odom-rot-bias 0.002` |' "$tmp/R.md"
check "both sections, logs first" test "$(grep -n 'robustness, logs -->' "$tmp/R.md" | head -1 | cut -d: -f1)" -lt "$(grep -n 'robustness, sim -->' "$tmp/R.md" | head -1 | cut -d: -f1)"
check "the logs section is kept" grep -q "^| mit-killian | 30 | 0-1 | $s30 |" "$tmp/R.md"
check "the simulated log is not kept (run.json regenerates it)" test ! -e "$S/office-none-seed0/sim/office.clf" -a -s "$S/office-none-seed0/sim/office.relations"

# --- Reuse: the same options reuse every run; --fresh and other options do not.
before=$(stat -c %Y.%N "$S"/*/eval.json | md5sum)
cp "$tmp/R.md" "$tmp/R1.md"
python3 "$tool" "${sim_args[@]}" "${common[@]}" > /dev/null 2> "$tmp/err.txt"
check "a second run reuses all 8 runs" test "$(grep -c ': cached ' "$tmp/err.txt")" -eq 8
check "and writes the same tables" cmp -s <(grep '^| office' "$tmp/R.md") <(grep '^| office' "$tmp/R1.md")
check "its outputs untouched" test "$(stat -c %Y.%N "$S"/*/eval.json | md5sum)" = "$before"
python3 "$tool" "${sim_args[@]}" --faults none --fresh "${common[@]}" > /dev/null 2> "$tmp/err.txt"
check "--fresh makes them anew" test "$(grep -c ': cached ' "$tmp/err.txt")" -eq 0 -a "$(grep -c '^\[' "$tmp/err.txt")" -eq 2
python3 "$tool" "${sim_args[@]}" --faults none --particles 6 "${common[@]}" > /dev/null 2> "$tmp/err.txt"
check "other map options make them anew" test "$(grep -c ': cached ' "$tmp/err.txt")" -eq 0
check "and the section says so" grep -q '^\*\*Partial.*N = 6 (the matrix: 30))' "$tmp/R.md"

# --- A failed run: reported in its cell and row, the others go on, the exit is non-zero.
cat > "$tmp/flaky" <<EOF
#!/bin/sh
case " \$* " in *" map "*"--seed 1 "*) echo "flaky: no" >&2; exit 3 ;; esac
exec "$bin" "\$@"
EOF
chmod +x "$tmp/flaky"
python3 "$tool" "${sim_args[@]}" --faults none,heading-bias --bin "$tmp/flaky" --out "$tmp/F.md" --work "$tmp/fwork" \
  --jobs 2 --threads 1 > /dev/null 2> "$tmp/err.txt"
check "a failed run makes the exit non-zero" test $? -ne 0
check "and is named on stderr" grep -q 'failed: office-bias0.002-seed1: flaky map exited 3: flaky: no' "$tmp/err.txt"
check "its cell counts it and fails its bound" grep -q '^| office | heading-bias | 0.002 rad/m | .* | ≤ 1.5x ✗ (runs failed) | [0-9.]* | [0-9]* | 1 |' "$tmp/F.md"
check "its row says why" grep -q '^| office | heading-bias | 0.002 rad/m | 1 | failed: flaky map exited 3' "$tmp/F.md"
check "the other seed is in the table" grep -q '^| office | heading-bias | 0.002 rad/m | 0 | [0-9]*/[0-9]* |' "$tmp/F.md"
python3 "$tool" --robustness sim --faults latency,wobble "${common[@]}" > /dev/null 2> "$tmp/err.txt"
check "an unknown fault fails, naming it" grep -q 'unknown wobble' "$tmp/err.txt"

# --- The main tables keep the robustness sections.
cp "$tmp/sim/office.relations" "$tmp/data/aces.relations"
cp "$tmp/data/mit-killian.clf.gz" "$tmp/data/aces.clf.gz"
python3 "$tool" --datasets "$tmp/data" --bin "$bin" --particles 8 --threads 1 --seeds 0 \
  --out "$tmp/R.md" --work "$tmp/main" aces > /dev/null 2>&1
check "the main tables run" grep -q '^| aces | defaults | 0 |' "$tmp/R.md"
check "and keep both robustness sections" test "$(grep -c '^<!-- tools/docs/results.py: robustness, ' "$tmp/R.md")" -eq 2
check "each once" test "$(grep -c "^| mit-killian | 30 | 0-1 | $s30 |" "$tmp/R.md")" -eq 1
finish
