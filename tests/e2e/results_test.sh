#!/usr/bin/env bash
# tools/docs/results.py on a simulated log laid out like the benchmark datasets:
# every run's row is its own eval, the summary's mean, median and worst are
# those of the runs, both settings run (the preset without loop closure), a
# missing log is skipped and a missing binary fails.
# Usage: results_test.sh PATH/TO/rbpf-slam PATH/TO/tools/docs/results.py
set -u
bin=$1
tool=$2
. "$(dirname "$0")/check.sh"
mkdir -p "$tmp/data"
"$bin" simulate --out "$tmp/sim/office.clf" --duration 60 > /dev/null 2>&1
check "simulate exits 0" test $? -eq 0
gzip -c "$tmp/sim/office.clf" > "$tmp/data/office.clf.gz"
cp "$tmp/sim/office.relations" "$tmp/data/office.relations"
python3 "$tool" --datasets "$tmp/data" --bin "$bin" --particles 8 --threads 1 --seeds 0-2 \
  --out "$tmp/R.md" --work "$tmp/work" office nowhere > /dev/null 2> "$tmp/err.txt"
check "results.py exits 0" test $? -eq 0
cat "$tmp/R.md"
check "a missing log is skipped, by name" grep -q 'skipping nowhere: not found' "$tmp/err.txt"
means=()
for s in 0 1 2; do
  "$bin" eval --relations "$tmp/data/office.relations" "$tmp/work/office-defaults-seed$s/trajectory.txt" > "$tmp/eval.txt"
  mean=$(sed -n 's/^translational error: \([0-9.]*\) +- \([0-9.]*\) m.*/\1 ± \2/p' "$tmp/eval.txt")
  check "seed $s: eval printed a mean ($mean)" test -n "$mean"
  check "seed $s: its row carries eval's mean" grep -q "^| office | defaults | $s | [0-9]*/[0-9]* | $mean |" "$tmp/R.md"
  means+=("${mean%% *}")
done
stats=$(printf '%s\n' "${means[@]}" | python3 -c "
import statistics, sys
v = [float(x) for x in sys.stdin]
print(f'{statistics.mean(v):.4f} | {statistics.median(v):.4f} | {max(v):.4f} | {min(v):.4f}')")
check "the summary row: mean, median, worst, best of the seeds ($stats)" \
  grep -q "^| office | defaults | 0-2 | $stats |" "$tmp/R.md"
check "the preset ran at every seed" grep -c "^| office | --preset gmapping | [012] |" "$tmp/R.md"
check "the preset has no loop closure" grep -q '"loop_closure": false' "$tmp/work/office-gmapping-seed0/summary.json"
check "the defaults have it" grep -q '"loop_closure": true' "$tmp/work/office-defaults-seed0/summary.json"
check "no bound for an unknown log" grep -q "^| office | defaults | 0-2 | $stats |  |  |" "$tmp/R.md"
# Under MIT Killian's name: its bounds, its own seeds, and the map pictures.
mkdir -p "$tmp/mit" "$tmp/M"
printf '# Benchmarks\n\nkept text\n' > "$tmp/M/BENCHMARKS.md"
"$bin" simulate --out "$tmp/short/office.clf" --duration 20 > /dev/null 2>&1
gzip -c "$tmp/short/office.clf" > "$tmp/mit/mit-killian.clf.gz"
cp "$tmp/short/office.relations" "$tmp/mit/mit-killian.relations"
python3 "$tool" --datasets "$tmp/mit" --bin "$bin" --particles 8 --threads 1 --mit-seeds 0-1 \
  --out "$tmp/M/RESULTS.md" --work "$tmp/mwork" mit-killian > /dev/null 2>&1
check "results.py mit-killian exits 0" test $? -eq 0
check "MIT's bounds on the mean and the worst seed" \
  grep -q "^| mit-killian | defaults | 0-1 | .* | ≤ 0.100 [✓✗] | ≤ 0.200 [✓✗] |" "$tmp/M/RESULTS.md"
check "the preset's bound" grep -q "^| mit-killian | --preset gmapping | 0-1 | .* | ≤ 1.320 [✓✗] |" "$tmp/M/RESULTS.md"
check "the map pictures" test -s "$tmp/M/results/mit-killian-defaults-seed0.png" -a -s "$tmp/M/results/mit-killian-gmapping-seed0.png"
check "linked from the page" grep -q "(results/mit-killian-defaults-seed0.png)" "$tmp/M/RESULTS.md"
check "the cost section in BENCHMARKS.md" grep -q "^| office | defaults | 0-2 | " "$tmp/BENCHMARKS.md"
python3 "$tool" --datasets "$tmp/mit" --bin "$bin" --particles 8 --threads 1 --mit-seeds 0 \
  --out "$tmp/M/RESULTS.md" --work "$tmp/mwork" mit-killian > /dev/null 2>&1
check "a second run replaces its section" test "$(grep -c 'loop-closure cost -->' "$tmp/M/BENCHMARKS.md")" -eq 1
check "and keeps the page's own text" grep -q '^kept text$' "$tmp/M/BENCHMARKS.md"
python3 "$tool" --datasets "$tmp/data" --bin "$tmp/no-such-binary" --out "$tmp/R2.md" --work "$tmp/w2" office > /dev/null 2>&1
check "a missing binary fails" test $? -ne 0
finish
