#!/usr/bin/env bash
# The README demo: build, simulate the built-in world, map it, score the map.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
# Only the command it runs (not the tests, which tools/test.sh builds).
cmake --preset default > /dev/null
cmake --build --preset default --target rbpf-slam -j "$(nproc)"
out=${1:-out/demo}
bin=build/src/app/rbpf-slam
"$bin" simulate --out "$out/office.clf"
"$bin" map "$out/office.clf" --out "$out/map"
echo
echo "accuracy against the simulator's ground truth (Kuemmerle et al. 2009 metric):"
"$bin" eval --relations "$out/office.relations" "$out/map/trajectory.txt"
echo
echo "map: $out/map/map.png (and map.pgm + map.yaml for ROS map_server)"
