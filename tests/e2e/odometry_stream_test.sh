#!/usr/bin/env bash
# Odometry as its own stream, as on a robot:
#   1. `simulate --odom-rate 50` writes exact-time ODOM lines at their own
#      phase beside the scans, and `map` (which reads each scan's own
#      odometry) maps that log exactly as the log without them;
#   2. carmen2lcm --odometry-source odom publishes them as their own pose_t
#      stream and the laser without odometry; `live` interpolates the odometry
#      at each scan's time and maps within 0.005 m of `map` on the log;
#      and publishes the corrected pose with every odometry message;
#   3. with the laser stamps put 0.1 s off (--laser-time-offset 0.1) the
#      offset fit in summary.json points back to the true offset, 0;
#   4. odometry at 7 Hz, whose messages fall at a different moment before
#      each scan (0 to 143 ms; at 50 Hz, phase-locked to the 5 Hz laser, it is
#      always 13 ms, an offset the filter absorbs): interpolated, live still
#      maps within 0.005 m of map; the latest-message rule measures worse.
# Usage: odometry_stream_test.sh RBPF_SLAM CARMEN2LCM PYTHON
# Exit 77 (skipped) without lcm-logplayer or the Python tools.
set -u
bin=$1 conv=$2 python=$3
command -v lcm-logplayer > /dev/null || { echo "SKIP: no lcm-logplayer (apt-get install liblcm-bin)"; exit 77; }
"$python" -c "import json" 2> /dev/null || { echo "SKIP: no $python (run tools/setup-venv.sh)"; exit 77; }
. "$(dirname "$0")/check.sh"
trap 'kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"' EXIT
port=$((17000 + ($$ * 3) % 20000))
url() { echo "udpm://239.255.76.67:$(( port + $1 ))?ttl=0"; }
json() { "$python" -c "import json, sys; d = json.load(open(sys.argv[1])); print($2)" "$1"; }
error_of() { "$bin" eval "$1" --relations "$tmp/odom.relations" | awk '/translational error/ { print $3 }'; }
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; exit !(d <= t && d >= -t) }'; }

# 1. The log with its odometry stream.
"$bin" simulate --world office --duration 150 --out "$tmp/plain.clf" > /dev/null || { echo "FAIL: simulate"; exit 1; }
"$bin" simulate --world office --duration 150 --odom-rate 50 --out "$tmp/odom.clf" > /dev/null
check "simulate --odom-rate 50 writes 50 ODOM lines per second" \
    test "$(grep -c '^ODOM' "$tmp/odom.clf")" -ge 7500
check "the scans are those of the log without the stream" cmp <(grep -v '^ODOM' "$tmp/odom.clf") "$tmp/plain.clf"
check "an ODOM line falls between the scans, at its own phase" grep -q '^ODOM .* 1000.007000 sim 1000.007000$' "$tmp/odom.clf"
"$bin" map "$tmp/odom.clf" --out "$tmp/direct" --particles 30 --quiet
"$bin" map "$tmp/plain.clf" --out "$tmp/plain" --particles 30 --quiet
check "map reads each scan's own odometry: the stream changes nothing" \
    cmp "$tmp/direct/trajectory.txt" "$tmp/plain/trajectory.txt"

# 2. Replayed as a robot publishes it.
"$conv" "$tmp/odom.clf" "$tmp/odom.lcmlog" --odometry-source odom > "$tmp/conv.log"
cat "$tmp/conv.log"
check "carmen2lcm publishes the ODOM lines as their own stream" grep -q "odometry messages (from the ODOM lines)" "$tmp/conv.log"
replay() {  # OUT URL_SALT LCMLOG LIVE_OPTIONS...
  local out=$1 u log=$3; u=$(url "$2"); shift 3
  "$bin" live --out "$out" --particles 30 --lcm-url "$u" --idle-exit 4 --max-pending 100000 "$@" \
      > "$out.log" 2>&1 &
  local live=$!
  for _ in $(seq 100); do grep -q "^live:" "$out.log" && break; sleep 0.2; done
  lcm-logplayer -s 20 -l "$u" "$log" > /dev/null
  wait "$live"
}
replay "$tmp/live" 1 "$tmp/odom.lcmlog"
check "live exits 0" test $? -eq 0
cat "$tmp/live.log"
s=$tmp/live/summary.json
check "every scan was paired by interpolation (none dropped, none extrapolated)" test \
    "$(json "$s" "d['scans']['processed'] > 0 and d['scans']['dropped_busy'] + d['scans']['without_odometry'] + d['scans']['older_than_odometry'] + d['scans']['in_odometry_gap'] + d['scans']['odometry_timeout'] + d['scans']['odometry_extrapolated']")" = 0
check "summary.json counts the odometry messages" test "$(json "$s" "d['scans']['odometry_messages']")" -ge 7500
# The ODOM lines after the first scan's update (10 per scan interval).
check "live published the corrected pose at the odometry's rate (RBPF_ROBOT_POSE)" \
    test "$(json "$s" "d['scans']['robot_poses_published']")" -ge 7400
e_map=$(error_of "$tmp/direct/trajectory.txt") e_live=$(error_of "$tmp/live/trajectory.txt")
echo "translational error: map $e_map m, live on the odometry stream $e_live m"
check "live on the odometry stream maps within 0.005 m of map ($e_live vs $e_map)" \
    within "$e_map" "$e_live" 0.005

# 3. The offset fit.
replay "$tmp/off" 2 "$tmp/odom.lcmlog" --laser-time-offset 0.1 --no-publish
check "live --laser-time-offset 0.1 exits 0" test $? -eq 0
fitted=$(json "$tmp/off/summary.json" "d['scans']['laser_time_offset']['fitted_s']")
echo "applied 0.1 s, fitted $fitted s"
check "the fit says the laser is on time (|fitted| <= 0.04 s, not 0.1)" \
    awk -v f="$fitted" 'BEGIN { exit !(f != "None" && f <= 0.04 && f >= -0.04) }'

# 4. 7 Hz odometry: interpolation against the latest message.
"$bin" simulate --world office --duration 150 --odom-rate 7 --odom-phase 0.01 --out "$tmp/odom7.clf" > /dev/null
"$conv" "$tmp/odom7.clf" "$tmp/odom7.lcmlog" --odometry-source odom > /dev/null
replay "$tmp/live7" 3 "$tmp/odom7.lcmlog" --no-publish
replay "$tmp/latest7" 4 "$tmp/odom7.lcmlog" --no-publish --odometry-pairing latest
e7=$(error_of "$tmp/live7/trajectory.txt") l7=$(error_of "$tmp/latest7/trajectory.txt")
echo "7 Hz odometry: interpolated $e7 m, latest message $l7 m, map on the log $e_map m"
check "7 Hz odometry, interpolated: within 0.005 m of map ($e7 vs $e_map)" within "$e_map" "$e7" 0.005
check "the latest-message rule measures worse by over 0.005 m ($l7 vs $e7)" \
    awk -v a="$e7" -v b="$l7" 'BEGIN { exit !(b > a + 0.005) }'
finish
