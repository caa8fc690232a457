#!/usr/bin/env bash
# tools/research/particle-spread on a short simulated log: one row per checkpoint and
# one at the end, each row's numbers consistent with each other, the final
# accuracy of the simulated world, and clear errors for bad input.
# Usage: particle_spread_test.sh PATH/TO/rbpf-slam PATH/TO/particle-spread
set -u
bin=$1
spread=$2
. "$(dirname "$0")/check.sh"

"$bin" simulate --out "$tmp/office.clf" --duration 120 > /dev/null 2>&1
"$spread" "$tmp/office.clf" --relations "$tmp/office.relations" --every 40 --particles 6 --threads 2 \
  --seed 1 > "$tmp/rows.txt" 2> "$tmp/err.txt"
check "exits 0" test $? -eq 0
grep -v '^#' "$tmp/rows.txt" > "$tmp/data.txt"
check "rows at 40, 80 s and the end" test "$(wc -l < "$tmp/data.txt")" -eq 3
relations=$(grep -vc '^#' "$tmp/office.relations")
# Columns: t_s relations best min median max ancestor updates resamplings.
check "every row is consistent" awk -v total="$relations" '
  NF != 9 { exit 1 }
  $3 < $4 || $3 > $6 || $4 > $5 || $5 > $6 { exit 1 }   # min <= best, median <= max
  $7 > $8 || $2 < prev || $1 < prev_t { exit 1 }        # ancestor <= updates, times grow
  { prev = $2; prev_t = $1; last_rel = $2; last_best = $3 }
  END { if (last_rel != total || last_best > 0.05 || last_best <= 0) exit 1 }' "$tmp/data.txt"
check "the first row is at 40 s" awk 'NR == 1 && ($1 < 39 || $1 > 40) { exit 1 }' "$tmp/data.txt"

"$spread" "$tmp/office.clf" --relations "$tmp/none.relations" > /dev/null 2> "$tmp/err2.txt"
check "a missing relations file fails" test $? -eq 1
check "... naming the file" grep -q 'none.relations' "$tmp/err2.txt"
"$spread" "$tmp/office.clf" --relations "$tmp/office.relations" --set particles=0 > /dev/null 2> "$tmp/err3.txt"
check "a bad parameter fails with its message" grep -q 'particles' "$tmp/err3.txt"
: > "$tmp/empty.clf"
"$spread" "$tmp/empty.clf" --relations "$tmp/office.relations" > /dev/null 2> "$tmp/err4.txt"
check "a log without scans fails" test $? -eq 1
check "... saying so" grep -q 'no laser scan' "$tmp/err4.txt"

finish
