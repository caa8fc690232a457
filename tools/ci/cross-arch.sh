#!/usr/bin/env bash
# Across architectures (issue #18, docs/BOARDS.md "armhf against the host"):
# maps the Intel Research Lab log in full with the armhf build under qemu-arm
# (which matches in single precision) and with the host build (double), the
# same settings and seed, and fails if their translational errors (Kümmerle
# et al.'s metric) differ by more than 0.001 m.
#   tools/ci/cross-arch.sh [--seeds "0 1 2"] [--threads N] [--tolerance M]
# Needs build/ (tools/ci/build.sh) and build-armhf/ (tools/ci/cross-test.sh armhf).
# The log comes from $RBPF_DATASETS or ../shared/datasets; without it the
# check is skipped with a message. About 4 minutes a seed under qemu here
# (2 threads; 8 at 1 thread on a loaded machine).
set -euo pipefail
usage() { echo "usage: tools/ci/cross-arch.sh [--seeds \"0 1 2\"] [--threads N] [--tolerance M]" >&2; exit 2; }
data=${RBPF_DATASETS:-}
[ -n "$data" ] && data=$(realpath -m "$data")  # relative to the caller's directory
cd "$(dirname "$0")/../.."
[ -n "$data" ] || data=../shared/datasets
seeds="0" threads=2 tolerance=0.001
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || usage
  case "$1" in
    --seeds) seeds=$2 ;;
    --threads) threads=$2 ;;
    --tolerance) tolerance=$2 ;;
    *) usage ;;
  esac
  shift 2
done
if [ ! -f "$data/intel.clf.gz" ] || [ ! -f "$data/intel.relations" ]; then
  echo "cross-arch: SKIPPED, no intel.clf.gz and intel.relations in $data (set RBPF_DATASETS)"
  exit 0
fi
host=build/src/app/rbpf-slam board=build-armhf/src/app/rbpf-slam
for b in "$host" "$board"; do
  [ -x "$b" ] || { echo "cross-arch: $b is missing (tools/ci/build.sh, tools/ci/cross-test.sh armhf)" >&2; exit 1; }
done
triplet=arm-linux-gnueabihf sysroot=$PWD/build-sysroot/armhf
emulator=(qemu-arm -L /usr/$triplet -cpu cortex-a9
          -E "LD_LIBRARY_PATH=/usr/$triplet/lib:$sysroot/lib/$triplet:$sysroot/usr/lib/$triplet")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
gunzip -c "$data/intel.clf.gz" > "$scratch/intel.clf"
# The translational error [m] of trajectory $1; fails unless eval gives one.
error() {
  local e
  e=$("$host" eval --relations "$data/intel.relations" "$1" | awk '/translational error/ { print $3 }')
  [[ "$e" =~ ^[0-9]+\.[0-9]+$ ]] || { echo "cross-arch: no translational error for $1" >&2; return 1; }
  echo "$e"
}
failed=0
for seed in $seeds; do
  start=$SECONDS
  "$host" map "$scratch/intel.clf" --out "$scratch/host-$seed" --seed "$seed" --threads "$threads" --quiet > /dev/null
  "${emulator[@]}" "$board" map "$scratch/intel.clf" --out "$scratch/armhf-$seed" --seed "$seed" \
    --threads "$threads" --quiet > /dev/null
  e_host=$(error "$scratch/host-$seed/trajectory.txt")
  e_board=$(error "$scratch/armhf-$seed/trajectory.txt")
  verdict=$(awk -v a="$e_board" -v b="$e_host" -v t="$tolerance" \
    'BEGIN { d = a - b; printf "%+.4f m", d; exit !(d <= t && d >= -t) }') && ok=1 || ok=0
  echo "cross-arch: Intel, seed $seed: armhf (float, qemu) $e_board m, host (double) $e_host m, difference $verdict ($((SECONDS - start)) s)"
  [ "$ok" = 1 ] || { echo "FAIL: armhf maps Intel more than $tolerance m off the host (seed $seed)" >&2; failed=1; }
done
exit "$failed"
