#!/usr/bin/env bash
# The LCM bridge end to end, over loopback multicast (ttl=0):
#   1. `map --publish` on the simulated world; the headless monitor rebuilds a
#      map.pgm byte-identical to the node's;
#   2. the same with a share of tile messages dropped on purpose: equal again
#      after the final keyframe;
#   3. a CARMEN log -> carmen2lcm -> lcm-logplayer -> `rbpf-slam live` gives the
#      trajectory and map of `rbpf-slam map` on the log when nothing is dropped;
#   4. --realtime paces the run by the log's timestamps;
#   5. a run with loop closures: the monitor receives each one (and ignores a
#      garbage LOOP_CLOSURE message), its map is still the node's;
# and in 1 and 2 the monitor's final line names the health verdict that the
# node's summary.json has.
# Usage: lcm_e2e_test.sh RBPF_SLAM CARMEN2LCM PYTHON MONITOR
# (the binaries may be qemu wrappers: the node then runs emulated, the monitor
# and lcm-logplayer on the host). Exit 77 (skipped) without the Python tools.
set -u
bin=$1 conv=$2 python=$3 monitor=$4
if ! "$python" -c "import lcm, numpy, matplotlib" 2> /dev/null; then
  echo "SKIP: $python lacks lcm/numpy/matplotlib (run tools/setup-venv.sh)"
  exit 77
fi
command -v lcm-logplayer > /dev/null || { echo "SKIP: no lcm-logplayer (apt-get install liblcm-bin)"; exit 77; }
. "$(dirname "$0")/check.sh"
trap 'kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"' EXIT
port=$((17000 + $$ % 20000))
url() { echo "udpm://239.255.76.67:$(( port + $1 ))?ttl=0"; }

"$bin" simulate --out "$tmp/sim.clf" --duration 120 > /dev/null || { echo "FAIL: simulate"; exit 1; }

# 1 and 2: publisher and monitor.
for drop in 0 0.4; do
  u=$(url 1); [ "$drop" = 0 ] || u=$(url 2)
  "$python" "$monitor" --lcm-url "$u" --exit-on-finish --timeout 300 --drop-tiles "$drop" \
      --save-map "$tmp/mon$drop" --snapshot "$tmp/mon$drop.png" > "$tmp/mon$drop.log" 2>&1 &
  mon=$!
  for _ in $(seq 50); do grep -q listening "$tmp/mon$drop.log" && break; sleep 0.2; done
  "$bin" map "$tmp/sim.clf" --out "$tmp/node$drop" --particles 8 --publish --lcm-url "$u" \
      --map-every 4 --keyframe-every 5 --quiet
  check "map --publish exits 0 (drop $drop)" test $? -eq 0
  wait "$mon"
  check "monitor saw the run finish (drop $drop)" test $? -eq 0
  cat "$tmp/mon$drop.log"
  check "monitor's map.pgm is the node's, byte for byte (drop $drop)" \
      cmp "$tmp/node$drop/map.pgm" "$tmp/mon$drop/map.pgm"
  check "monitor's map.yaml is the node's (drop $drop)" cmp "$tmp/node$drop/map.yaml" "$tmp/mon$drop/map.yaml"
  check "monitor wrote a snapshot (drop $drop)" test -s "$tmp/mon$drop.png"
  verdict=$("$python" -c "import json, sys; print(json.load(open(sys.argv[1]))['health']['verdict'])" \
      "$tmp/node$drop/summary.json")
  check "monitor shows the run's health from the status ($verdict, drop $drop)" \
      grep -q ", health $verdict\$" "$tmp/mon$drop.log"
done
check "tiles were dropped on purpose" grep -Eq ", [1-9][0-9]* dropped on purpose" "$tmp/mon0.4.log"
check "summary.json counts the published bytes" grep -q '"RBPF_MAP_TILES"' "$tmp/node0/summary.json"

# 3: an LCM log replayed into live.
"$conv" "$tmp/sim.clf" "$tmp/sim.lcmlog" > /dev/null
check "carmen2lcm writes a log" test -s "$tmp/sim.lcmlog"
u=$(url 3)
"$bin" live --out "$tmp/live" --particles 8 --lcm-url "$u" --idle-exit 4 --max-pending 100000 --no-publish \
    > "$tmp/live.log" 2>&1 &
live=$!
for _ in $(seq 100); do grep -q "^live:" "$tmp/live.log" && break; sleep 0.2; done
lcm-logplayer -s 20 -l "$u" "$tmp/sim.lcmlog" > /dev/null
wait "$live"
check "live exits 0 after the idle time" test $? -eq 0
cat "$tmp/live.log"
"$bin" map "$tmp/sim.clf" --out "$tmp/direct" --particles 8 --quiet
check "live dropped nothing" grep -q '"dropped_busy": 0' "$tmp/live/summary.json"
check "live trajectory equals map's" cmp "$tmp/direct/trajectory.txt" "$tmp/live/trajectory.txt"
check "live map equals map's" cmp "$tmp/direct/map.pgm" "$tmp/live/map.pgm"

# --realtime plays the log at its own pace: a 6 s log takes at least ~5 s.
"$bin" simulate --out "$tmp/short.clf" --duration 6 > /dev/null
t0=$(date +%s.%N)
"$bin" map "$tmp/short.clf" --out "$tmp/rt" --particles 4 --publish --realtime --lcm-url "$(url 4)" --quiet
t1=$(date +%s.%N)
took=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
check "--realtime takes the log's time ($took s for a 6 s log)" awk -v t="$took" 'BEGIN { exit !(t >= 5) }'

# 5: loop closures. Whether the simulated office run closes a loop depends on
# the filter and the world, so the closure checks follow its summary.json.
"$bin" simulate --world office --out "$tmp/office.clf" --duration 300 > /dev/null || { echo "FAIL: simulate office"; exit 1; }
u=$(url 5)
"$python" "$monitor" --lcm-url "$u" --exit-on-finish --timeout 300 --save-map "$tmp/monloop" \
    --snapshot "$tmp/monloop.png" > "$tmp/monloop.log" 2>&1 &
mon=$!
for _ in $(seq 50); do grep -q listening "$tmp/monloop.log" && break; sleep 0.2; done
"$python" -c "import lcm, sys; lc = lcm.LCM(sys.argv[1]); lc.publish('RBPF_LOOP_CLOSURE', b'junk'); \
lc.publish('RBPF_LOOP_CLOSURE', bytes(4096))" "$u"
"$bin" map "$tmp/office.clf" --out "$tmp/loop" --particles 8 --publish --lcm-url "$u" --map-every 4 \
    --keyframe-every 5 --set loop_min_travel_m=20 --quiet
check "map --publish exits 0 (loop closures)" test $? -eq 0
wait "$mon"
check "monitor saw the run finish (loop closures)" test $? -eq 0
cat "$tmp/monloop.log"
check "monitor ignored the garbage LOOP_CLOSURE messages" grep -q ", 2 rejected messages" "$tmp/monloop.log"
check "monitor's map.pgm is the node's (loop closures)" cmp "$tmp/loop/map.pgm" "$tmp/monloop/map.pgm"
read -r accepted nclosures < <("$python" -c "import json, sys; l = json.load(open(sys.argv[1]))['loop_closure']; \
print(l['accepted'], len(l['closures']))" "$tmp/loop/summary.json")
if [ "${accepted:-0}" -gt 0 ]; then
  check "monitor received the $accepted accepted closures ($((nclosures - accepted)) rejected)" \
      grep -q ", $accepted loop closures ($((nclosures - accepted)) rejected)" "$tmp/monloop.log"
  check "monitor's loop_closures.txt lists them" test "$(grep -vc '^#' "$tmp/monloop/loop_closures.txt")" -eq "$accepted"
  check "summary.json counts the LOOP_CLOSURE messages" "$python" -c "import json, sys; \
j = json.load(open(sys.argv[1])); sys.exit(j['lcm']['channels']['RBPF_LOOP_CLOSURE']['messages'] != $nclosures)" \
      "$tmp/loop/summary.json"
else
  echo "note: the office run closed no loop (summary.json loop_closure.accepted = ${accepted:-?}): closure checks skipped"
fi

finish
