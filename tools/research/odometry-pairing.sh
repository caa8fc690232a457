#!/usr/bin/env bash
# Odometry pairing over seeds (docs/LCM.md, "Odometry by time"): for each
# odometry rate, the simulated office (300 s, a 5 Hz laser, odometry as its
# own stream at that rate) mapped three ways with 30 particles: `map` on the
# log (each scan's own odometry), and the log replayed through
# `carmen2lcm --odometry-source odom` into `live` with the odometry
# interpolated at each scan's time, and with the latest message. Prints the
# translational error (Kümmerle metric against the simulator's relations) per
# seed and mean / median / worst per column.
# Usage: tools/research/odometry-pairing.sh [--bin B] [--conv C] [--seeds "1 2 3 4 5"] [--rates "50 10 7"]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=build/src/app/rbpf-slam conv=build/tools/carmen2lcm seeds="1 2 3 4 5" rates="50 10 7"
while [ $# -gt 0 ]; do
  case $1 in
    --bin) bin=$2; shift 2 ;;
    --conv) conv=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --rates) rates=$2; shift 2 ;;
    *) echo "usage: $0 [--bin B] [--conv C] [--seeds LIST] [--rates LIST]" >&2; exit 2 ;;
  esac
done
command -v lcm-logplayer > /dev/null || { echo "needs lcm-logplayer (apt-get install liblcm-bin)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2> /dev/null; rm -rf "$tmp"' EXIT
url="udpm://239.255.76.67:$((23000 + $$ % 9000))?ttl=0"
error_of() { "$bin" eval "$1" --relations "$2" | awk '/translational error/ { print $3 }'; }

echo "rate_hz seed map interpolate latest" > "$tmp/table"
for rate in $rates; do
  for seed in $seeds; do
    d=$tmp/r${rate}s$seed
    mkdir -p "$d"
    # The phase: 10 ms after a whole number of odometry periods from the first scan.
    "$bin" simulate --world office --duration 300 --seed "$seed" --odom-rate "$rate" --odom-phase 0.01 \
        --out "$d/sim.clf" > /dev/null
    "$conv" "$d/sim.clf" "$d/sim.lcmlog" --odometry-source odom > /dev/null
    "$bin" map "$d/sim.clf" --out "$d/map" --particles 30 --quiet
    row="$rate $seed $(error_of "$d/map/trajectory.txt" "$d/sim.relations")"
    for pairing in interpolate latest; do
      "$bin" live --out "$d/$pairing" --particles 30 --lcm-url "$url" --idle-exit 3 --max-pending 100000 \
          --no-publish --quiet --odometry-pairing "$pairing" > "$d/$pairing.log" 2>&1 &
      live=$!
      sleep 1
      lcm-logplayer -s 10 -l "$url" "$d/sim.lcmlog" > /dev/null
      wait "$live"
      row="$row $(error_of "$d/$pairing/trajectory.txt" "$d/sim.relations")"
    done
    echo "$row" | tee -a "$tmp/table"
  done
done
python3 - "$tmp/table" <<'EOF'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]).read().splitlines()[1:]]
print("\n| odometry | seeds | map on the log (m) | live, interpolated (m) | live, latest message (m) |")
print("|---|---|---|---|---|")
for rate in dict.fromkeys(r[0] for r in rows):
    rs = [r for r in rows if r[0] == rate]
    cell = lambda i: "%.4f / %.4f / %.4f" % (statistics.mean(float(r[i]) for r in rs),
                                            statistics.median(float(r[i]) for r in rs), max(float(r[i]) for r in rs))
    print("| %s Hz | %s | %s | %s | %s |" % (rate, " ".join(r[1] for r in rs), cell(2), cell(3), cell(4)))
print("\n(mean / median / worst translational error)")
EOF
