#!/usr/bin/env bash
# The rbpf-slam command line: the README demo's steps, outputs, and clear
# errors for bad input. Usage: cli_test.sh PATH/TO/rbpf-slam
set -u
bin=$1
. "$(dirname "$0")/check.sh"
contains() { grep -q -- "$2" "$1"; }

# simulate -> map -> eval, as in the README demo (a short run)
"$bin" simulate --out "$tmp/sim/office.clf" --duration 60 > "$tmp/sim.out" 2>&1
check "simulate writes log, ground truth, relations" \
  test -s "$tmp/sim/office.clf" -a -s "$tmp/sim/office.gt.txt" -a -s "$tmp/sim/office.relations"
"$bin" map "$tmp/sim/office.clf" --out "$tmp/out" --particles 8 --threads 2 --seed 3 > "$tmp/map.out" 2>&1
check "map exits 0" test $? -eq 0
for f in map.pgm map.yaml map.png trajectory.txt summary.json; do
  check "map writes $f" test -s "$tmp/out/$f"
done
scans=$(grep -c '^FLASER' "$tmp/sim/office.clf")
check "trajectory has one line per scan ($scans)" test "$(wc -l < "$tmp/out/trajectory.txt")" -eq "$scans"
check "summary counts the scans" contains "$tmp/out/summary.json" "\"read\": $scans"
check "summary has peak RSS" contains "$tmp/out/summary.json" '"peak_rss_bytes"'
check "yaml names the pgm" contains "$tmp/out/map.yaml" 'image: map.pgm'
"$bin" eval --relations "$tmp/sim/office.relations" "$tmp/out/trajectory.txt" > "$tmp/eval.out" 2>&1
check "eval exits 0" test $? -eq 0
check "eval prints the translational error" contains "$tmp/eval.out" 'translational error'

# The health signal: a clean run is ok and prints no warning. A log whose
# odometry never moves (simulate --odom none) is mapped by the per-scan
# tracker as laser-only odometry, and says so in summary.json; without the
# tracker the filter never moves, and the run says it is degraded.
check "a clean run's health is ok" contains "$tmp/out/summary.json" '"verdict": "ok"'
check "a clean run prints no health warning" test "$(grep -c 'the run looks' "$tmp/map.out")" -eq 0
"$bin" simulate --out "$tmp/sim/still.clf" --duration 60 --odom none > /dev/null 2>&1
"$bin" map "$tmp/sim/still.clf" --out "$tmp/laser" --particles 8 --quiet --set scan_tracker=true > "$tmp/laser.out" 2>&1
check "map without odometry exits 0" test $? -eq 0
check "... the tracker is the odometry" contains "$tmp/laser/summary.json" '"laser_only": true'
check "... and the run is ok" contains "$tmp/laser/summary.json" '"verdict": "ok"'
"$bin" eval --relations "$tmp/sim/still.relations" "$tmp/laser/trajectory.txt" --json "$tmp/laser.eval.json" > /dev/null 2>&1
check "... and maps the lap within 0.1 m" \
  test "$(python3 -c "import json, sys; print(json.load(open(sys.argv[1]))['trans_m']['mean'] < 0.1)" "$tmp/laser.eval.json")" = True
"$bin" map "$tmp/sim/still.clf" --out "$tmp/still" --particles 8 --quiet --set scan_tracker=false > "$tmp/still.out" 2>&1
check "map without odometry or tracker exits 0" test $? -eq 0
check "... is not ok" contains "$tmp/still/summary.json" '"verdict": "degraded"'
check "... and map warns on stderr, naming the check" contains "$tmp/still.out" 'warning: the run looks degraded'
check "... with the reason" contains "$tmp/still.out" 'the odometry never moved'

# Same seed, same output; thread count does not matter.
"$bin" map "$tmp/sim/office.clf" --out "$tmp/out1" --particles 8 --threads 1 --seed 3 --quiet
check "1 and 2 threads give the same trajectory" cmp -s "$tmp/out/trajectory.txt" "$tmp/out1/trajectory.txt"
check "1 and 2 threads give the same map" cmp -s "$tmp/out/map.pgm" "$tmp/out1/map.pgm"

# Board profiles: applied and reported; an unknown one is named with the known ones.
"$bin" map "$tmp/sim/office.clf" --out "$tmp/board" --particles 4 --board odroid-x2 > "$tmp/b1" 2>&1
check "--board applies the profile and says so" contains "$tmp/b1" 'board odroid-x2'
check "--board sets the threads" contains "$tmp/b1" '4 threads'
"$bin" map "$tmp/sim/office.clf" --out "$tmp/board2" --board no-such-board > "$tmp/b2" 2>&1
check "unknown board fails, listing the known ones" contains "$tmp/b2" 'eeepc-1015'

# Bad input: clear messages, no crash.
"$bin" map "$tmp/missing.clf" --out "$tmp/x" > "$tmp/e1" 2>&1
check "missing log fails" test $? -eq 1
check "missing log is named" contains "$tmp/e1" 'missing.clf'
"$bin" map "$tmp/sim/office.clf" --out "$tmp/x" --set bogus=1 > "$tmp/e2" 2>&1
check "unknown parameter fails, named" contains "$tmp/e2" "unknown parameter 'bogus'"
"$bin" map "$tmp/sim/office.clf" --out "$tmp/x" --particles 0 > "$tmp/e3" 2>&1
check "invalid particle count is explained" contains "$tmp/e3" 'particles must be'
{ head -n 20 "$tmp/sim/office.clf"; echo "FLASER 180 1.0 2.0"; tail -n +21 "$tmp/sim/office.clf"; } > "$tmp/bad.clf"
"$bin" map "$tmp/bad.clf" --out "$tmp/bad" --particles 4 --quiet > "$tmp/e4" 2>&1
check "malformed line is skipped by default" test $? -eq 0
check "malformed line is reported with its number" contains "$tmp/e4" 'bad.clf:21:'
check "skipped line is counted" contains "$tmp/bad/summary.json" '"skipped_lines": 1'
"$bin" map "$tmp/bad.clf" --out "$tmp/bad2" --particles 4 --strict > "$tmp/e5" 2>&1
check "--strict stops at the malformed line" test $? -ne 0
check "--strict names the line" contains "$tmp/e5" 'bad.clf:21:'
gzip -c "$tmp/sim/office.clf" > "$tmp/full.clf.gz"
head -c $(( $(stat -c %s "$tmp/full.clf.gz") / 2 )) "$tmp/full.clf.gz" > "$tmp/trunc.clf.gz"
"$bin" map "$tmp/trunc.clf.gz" --out "$tmp/trunc" --particles 4 --quiet > "$tmp/e6" 2>&1
check "truncated .gz still maps what was read" test -s "$tmp/trunc/map.pgm"
check "truncated .gz is reported" contains "$tmp/e6" 'truncated'

finish
