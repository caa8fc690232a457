#!/usr/bin/env bash
# `live` under load (issue #16, item 6), two runs over LCM loopback on this
# machine, both with the Eee PC profile (--board eeepc-1015: 2 threads, its
# particles and its 600 MiB memory budget), results printed and written to
# OUT/load-test.json:
#   A. rate: a simulated robot with a 40 Hz, 720-beam laser and 100 Hz
#      odometry as separate streams, replayed in real time (lcm-logplayer at
#      speed 1) into `live --max-pending 1`: does it keep up? Scans may be
#      dropped only by design (arriving while an update runs: dropped_busy),
#      none for want of odometry; live must finish within a second of the
#      replay's end (plus --idle-exit).
#   B. endurance: one hour of the simulated robot (10 Hz, 360 beams, 50 Hz
#      odometry), replayed at --hour-speed (4: 15 min): the RSS trace must
#      stay under the budget, and its growth over the hour is reported.
# Usage: tools/research/load-test.sh [--bin build/src/app/rbpf-slam] [--conv build/tools/carmen2lcm]
#                           [--rate-duration 180] [--hour-speed 4] [--skip-hour] [--out DIR]
# Needs lcm-logplayer (liblcm-bin) and python3. Timings depend on the machine
# and its load: say which machine gave them.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/src/app/rbpf-slam conv=build/tools/carmen2lcm rate_duration=180 hour_speed=4 skip_hour=0
out=$(mktemp -d /tmp/rbpf-load.XXXXXX)
while [ $# -gt 0 ]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --conv) conv=$2; shift 2 ;;
    --rate-duration) rate_duration=$2; shift 2 ;;
    --hour-speed) hour_speed=$2; shift 2 ;;
    --skip-hour) skip_hour=1; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--bin B] [--conv C] [--rate-duration S] [--hour-speed N] [--skip-hour] [--out DIR]" >&2; exit 2 ;;
  esac
done
mkdir -p "$out"
command -v lcm-logplayer > /dev/null || { echo "load-test: needs lcm-logplayer (apt-get install liblcm-bin)" >&2; exit 1; }
idle=3
url="udpm://239.255.76.67:$((21000 + $$ % 9000))?ttl=0"

# run NAME SPEED SIM_OPTIONS...: simulate, convert, replay into live; prints the wall time from the
# replay's end to live's exit.
run() {
  local name=$1 speed=$2; shift 2
  local d=$out/$name
  mkdir -p "$d"
  "$bin" simulate --world office "$@" --out "$d/sim.clf" > /dev/null
  "$conv" "$d/sim.clf" "$d/sim.lcmlog" --odometry-source odom > /dev/null
  "$bin" live --out "$d/live" --board eeepc-1015 --lcm-url "$url" --idle-exit "$idle" --quiet --no-publish \
      > "$d/live.log" 2>&1 &
  local live=$!
  sleep 1
  lcm-logplayer -s "$speed" -l "$url" "$d/sim.lcmlog" > /dev/null
  local t0; t0=$(date +%s.%N)
  wait "$live"
  local t1; t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v i="$idle" 'BEGIN { printf "%.2f", b - a - i }' > "$d/lag_s"
}

echo "A. 40 Hz laser (720 beams) + 100 Hz odometry, ${rate_duration} s in real time, --board eeepc-1015"
run rate 1 --duration "$rate_duration" --scan-rate 40 --beams 720 --odom-rate 100 --odom-phase 0.003
if [ "$skip_hour" = 0 ]; then
  echo "B. one hour (10 Hz laser, 360 beams, 50 Hz odometry) at ${hour_speed}x"
  run hour "$hour_speed" --duration 3600 --scan-rate 10 --beams 360 --odom-rate 50
fi

python3 - "$out" "$skip_hour" <<'EOF'
import json, os, sys
out, skip_hour = sys.argv[1], sys.argv[2] == "1"
report, ok = {}, True
for name in ["rate"] + ([] if skip_hour else ["hour"]):
    d = os.path.join(out, name)
    s = json.load(open(os.path.join(d, "live", "summary.json")))
    sc = s["scans"]
    lag = float(open(os.path.join(d, "lag_s")).read())
    no_odometry = sum(sc[k] for k in ("without_odometry", "older_than_odometry", "in_odometry_gap", "odometry_timeout"))
    budget = s["memory_budget"]["budget_bytes"]
    rss = s["rss_trace"]["rss_bytes"] or [s["memory"]["peak_rss_bytes"]]
    r = {"laser_messages": sc["read"], "odometry_messages": sc["odometry_messages"],
         "dropped_busy": sc["dropped_busy"], "dropped_for_odometry": no_odometry,
         "extrapolated": sc["odometry_extrapolated"], "updates": s["filter"]["updates"],
         "particles": s["filter"]["particles_final"], "threads": s["filter"]["threads"],
         "update_ms_mean": s["update_ms"]["mean"], "update_ms_max": s["update_ms"]["max"],
         "lag_after_replay_s": lag, "peak_rss_mib": s["memory"]["peak_rss_bytes"] / 2**20,
         "rss_first_mib": rss[0] / 2**20, "rss_last_mib": rss[-1] / 2**20, "budget_mib": budget / 2**20}
    kept_up = no_odometry == 0 and lag <= 1.0
    under = budget == 0 or s["memory"]["peak_rss_bytes"] <= budget
    r["kept_up"], r["rss_under_budget"] = kept_up, under
    ok = ok and kept_up and under
    report[name] = r
    print("%s: %d scans, %d dropped while busy (%.1f%%), %d for want of odometry, %d updates of %d particles "
          "on %d threads, %.1f ms mean / %.1f ms max per update; live ended %.2f s after the replay (+ idle %s); "
          "RSS %.1f -> %.1f MiB (peak %.1f) of a %.0f MiB budget: %s" % (
              name, r["laser_messages"], r["dropped_busy"], 100.0 * r["dropped_busy"] / max(1, r["laser_messages"]),
              no_odometry, r["updates"], r["particles"], r["threads"], r["update_ms_mean"], r["update_ms_max"], lag,
              "3 s", r["rss_first_mib"], r["rss_last_mib"], r["peak_rss_mib"], r["budget_mib"],
              "kept up" if kept_up else "FELL BEHIND" if no_odometry == 0 else "LOST SCANS FOR ODOMETRY"))
json.dump(report, open(os.path.join(out, "load-test.json"), "w"), indent=1)
print("written: %s/load-test.json" % out)
sys.exit(0 if ok else 1)
EOF
