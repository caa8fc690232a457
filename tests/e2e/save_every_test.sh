#!/usr/bin/env bash
# Crash-safe outputs: `map --save-every` writes the outputs while it runs, each
# file atomically; a run killed with SIGKILL at any moment leaves a folder
# whose files are all complete (none truncated, whichever saves they are
# from), and a run left to finish marks its last save final.
# Usage: save_every_test.sh PATH/TO/rbpf-slam
set -u
bin=$1
. "$(dirname "$0")/check.sh"

# Each file of DIR whole: the PGM's size is its header's, the PNG ends with
# IEND, the YAML and trajectory end with a newline and every trajectory line
# has its four numbers, summary.json is a JSON object with its "save" block.
pgm_complete() {
  local f=$1 w h header
  read -r w h < <(sed -n 2p "$f")
  header=$(head -n 3 "$f" | wc -c)
  test "$(stat -c %s "$f")" -eq $((header + w * h))
}
png_complete() { test "$(tail -c 8 "$1" | head -c 4)" = "IEND"; }
ends_with_newline() { test -s "$1" && test "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n'; }
trajectory_complete() { ends_with_newline "$1" && awk 'NF != 4 { bad = 1 } END { exit bad }' "$1"; }
summary_complete() { ends_with_newline "$1" && grep -q '"save"' "$1" && tail -n 1 "$1" | grep -q '^}$'; }
outputs_complete() {
  local d=$1
  pgm_complete "$d/map.pgm" && png_complete "$d/map.png" && ends_with_newline "$d/map.yaml" &&
    grep -q 'image: map.pgm' "$d/map.yaml" && trajectory_complete "$d/trajectory.txt" &&
    summary_complete "$d/summary.json"
}
# summary.json's save.count (0 while there is none; other objects have counts too).
saves_of() {
  python3 -c 'import json, sys
try: print(json.load(open(sys.argv[1]))["save"]["count"])
except Exception: print(0)' "$1/summary.json"
}

"$bin" simulate --out "$tmp/long.clf" --duration 600 --seed 4 > /dev/null 2>&1
check "simulate writes the log" test -s "$tmp/long.clf"

# Kill three runs at different moments, once at least two saves are on disk.
for delay in 0.05 0.3 0.7; do
  out="$tmp/killed-$delay"
  "$bin" map "$tmp/long.clf" --out "$out" --save-every 0.1 --particles 30 --threads 2 --quiet > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 600); do  # up to 60 s (qemu is slow)
    if [ -s "$out/summary.json" ] && [ "$(saves_of "$out")" -ge 2 ] 2>/dev/null; then break; fi
    sleep 0.1
  done
  sleep "$delay"
  kill -9 "$pid" 2> /dev/null
  finished=$?
  wait "$pid" 2> /dev/null
  check "killed run ($delay s after its second save): a summary from a periodic save" \
    test "$(saves_of "$out")" -ge 2
  check "killed run ($delay s): every output file complete" outputs_complete "$out"
  if [ "$finished" -eq 0 ]; then
    check "killed run ($delay s): the summary is not marked final" grep -q '"final": false' "$out/summary.json"
  fi
done

# Left to finish: the last save is final and the files are the same as a run
# without --save-every (same seed, same trajectory and map).
"$bin" simulate --out "$tmp/short.clf" --duration 30 --seed 4 > /dev/null 2>&1
"$bin" map "$tmp/short.clf" --out "$tmp/periodic" --save-every 0.01 --particles 8 --quiet > /dev/null 2>&1
check "a run with --save-every exits 0" test $? -eq 0
"$bin" map "$tmp/short.clf" --out "$tmp/plain" --particles 8 --quiet > /dev/null 2>&1
check "its last save is final" grep -q '"final": true' "$tmp/periodic/summary.json"
check "it saved more than once" test "$(saves_of "$tmp/periodic")" -ge 2
check "the same trajectory as without --save-every" cmp -s "$tmp/periodic/trajectory.txt" "$tmp/plain/trajectory.txt"
check "the same map as without --save-every" cmp -s "$tmp/periodic/map.pgm" "$tmp/plain/map.pgm"
check "no temporary file left" test -z "$(ls "$tmp/periodic" | grep '\.tmp$')"

# Bad values are named.
"$bin" map "$tmp/short.clf" --out "$tmp/bad" --save-every -1 > "$tmp/bad.out" 2>&1
check "--save-every -1 fails" test $? -ne 0
check "... naming the option" grep -q -- '--save-every' "$tmp/bad.out"
"$bin" map "$tmp/short.clf" --out "$tmp/bad" --save-every nan > "$tmp/bad2.out" 2>&1
check "--save-every nan fails" test $? -ne 0

finish
