#!/usr/bin/env bash
# Same seed, same log: the trajectory, the map bytes and summary.json's
# figures other than times must be identical for 1, 2, 3, 4 and 8 threads and
# for the serial (no OpenMP) build. Usage: tools/ci/check-determinism.sh OPENMP_BIN SERIAL_BIN
set -euo pipefail
omp_bin=$1
serial_bin=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$omp_bin" simulate --out "$tmp/office.clf" --duration 150 --seed 11 > /dev/null
# Measured values (times, RSS, thread counts) are expected to differ.
strip_measured() {
  sed -e '/"time_s": {/,/}/d' -e '/"update_ms": {/,/}/d' -e '/peak_rss_bytes/d' \
      -e '/"rss_trace": {/,/^  }/d' -e '/"threads"/d' "$1"
}
run() {  # run NAME BIN THREADS
  "$2" map "$tmp/office.clf" --out "$tmp/$1" --particles 16 --threads "$3" --seed 4 \
       --set resample_threshold=0.9 --quiet
  strip_measured "$tmp/$1/summary.json" > "$tmp/$1/summary.stripped"
}
run serial "$serial_bin" 1
failures=0
passes=0
for t in 1 2 3 4 8; do
  run "omp$t" "$omp_bin" "$t"
  for f in trajectory.txt map.pgm summary.stripped; do
    if cmp -s "$tmp/serial/$f" "$tmp/omp$t/$f"; then
      passes=$((passes + 1))
    else
      echo "FAIL: $f differs between the serial build and $t threads"
      failures=$((failures + 1))
    fi
  done
done
echo "determinism checks: $passes passed, $failures failed"
exit $((failures > 0))
