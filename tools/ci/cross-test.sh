#!/usr/bin/env bash
# Cross-builds rbpf-slam for a board and runs its tests under qemu-user:
#   tools/ci/cross-test.sh armhf|aarch64|atom [--build-only]
# armhf: Odroid X2 (Cortex-A9), aarch64: Raspberry Pi 3/4, atom: Eee PC 1015.
# Installs what it needs (cross g++, qemu-user, file), unpacks the target
# sysroot (tools/ci/sysroot.sh), configures and builds with the CMake preset of
# that name into build-ARCH/, runs ctest without the benchmark-log tests
# (label "dataset": hours under emulation) and without the accuracy runs of
# the simulated faults and of results.py (sim_fault_*, results_*: the same
# code's accuracy, checked by the host builds; ten minutes under qemu), then
# packages the .deb, unpacks it
# into a scratch root and maps a short simulated run with the packaged binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
target=${1:?usage: tools/ci/cross-test.sh armhf|aarch64|atom [--build-only]}
build_only=0
[ "${2:-}" = "--build-only" ] && build_only=1
case "$target" in
  armhf)   triplet=arm-linux-gnueabihf; deb_arch=armhf; file_says="ARM, EABI5"
           emulator=(qemu-arm -L /usr/$triplet -cpu cortex-a9) ;;
  aarch64) triplet=aarch64-linux-gnu;   deb_arch=arm64; file_says="ARM aarch64"
           emulator=(qemu-aarch64 -L /usr/$triplet -cpu cortex-a53) ;;
  atom)    triplet="";                  deb_arch=amd64; file_says="x86-64"
           emulator=()  # native, as in toolchains/atom-n550.cmake, unless MOVBE is missing
           grep -qw movbe /proc/cpuinfo || emulator=(qemu-x86_64 -cpu Conroe,+movbe) ;;
  *) echo "tools/ci/cross-test.sh: unknown target '$target' (armhf, aarch64 or atom)" >&2; exit 2 ;;
esac
jobs=$(nproc)
start=$SECONDS
phase() { echo "== cross-test $target: $* ($((SECONDS - start)) s)"; }

phase "dependencies"
extra=(qemu-user file googletest)
[ -n "$triplet" ] && extra+=("g++-$triplet")
tools/install-deps.sh "${extra[@]}"
if [ -n "$triplet" ]; then
  tools/ci/sysroot.sh "$deb_arch"
  emulator+=(-E "LD_LIBRARY_PATH=/usr/$triplet/lib:$PWD/build-sysroot/$deb_arch/lib/$triplet:$PWD/build-sysroot/$deb_arch/usr/lib/$triplet")
fi

phase "configure and build (preset $target)"
cmake --preset "$target" > /dev/null
cmake --build --preset "$target" -j "$jobs"
bin=build-$target/src/app/rbpf-slam
file "$bin"
file "$bin" | grep -q "$file_says" || { echo "FAIL: $bin is not $file_says" >&2; exit 1; }
if [ "$target" = atom ]; then
  # Running on this host proves nothing about the Atom (qemu-user runs newer
  # instructions too): look for SSE4.x, POPCNT, CRC32, AVX (ymm/zmm) in the code.
  newer=$(objdump -d --no-show-raw-insn "$bin" "build-$target"/tests/*/*_test |
          grep -cE '[[:space:]](round[sp][sd]|pmulld|ptest|blendv?p[sd]|pblend(vb|w)|pextr[dq]|pinsr[dq]|pmin[su][dw]|pmax[su][dw]|popcnt|crc32|lzcnt|tzcnt)[[:space:]]|%[yz]mm' || true)
  echo "instructions beyond Bonnell in the binaries: $newer"
  [ "$newer" -eq 0 ] || { echo "FAIL: code the Atom N550 cannot run" >&2; exit 1; }
fi

if [ "$build_only" -eq 0 ]; then
  phase "ctest under emulation (without label dataset, sim_fault_*, results_*)"
  ctest --preset "$target" -j "$jobs" -E '^(sim_fault_|results_)'
fi

phase "package and run the packaged binary"
(cd "build-$target" && cpack -G DEB > /dev/null)
deb=$(ls "build-$target"/rbpf-slam_*_"$deb_arch".deb)
dpkg-deb --info "$deb" | grep -E "Architecture|Depends"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
dpkg-deb -x "$deb" "$scratch/root"
test -f "$scratch/root/usr/share/rbpf-slam/board/odroid-x2.json"
# The service and its settings (docs/BOARDS.md), the settings as conffiles.
dpkg-deb -c "$deb" | grep -E "lib/systemd/system/rbpf-slam.service|etc/rbpf-slam/(live.conf|params.json)"
test -f "$scratch/root/usr/lib/systemd/system/rbpf-slam.service"
test -f "$scratch/root/etc/rbpf-slam/live.conf"
dpkg-deb -I "$deb" conffiles | grep -qx /etc/rbpf-slam/live.conf
run=("${emulator[@]}" "$scratch/root/usr/bin/rbpf-slam")
"${run[@]}" simulate --out "$scratch/sim/office.clf" --duration 60 > /dev/null
"${run[@]}" map "$scratch/sim/office.clf" --out "$scratch/map" --particles 8 --seed 1
"${run[@]}" eval --relations "$scratch/sim/office.relations" "$scratch/map/trajectory.txt"
# Across architectures (issue #18): the same run by the host build (tools/ci/build.sh).
# aarch64 and the Atom give the host's trajectory byte for byte (every double
# beam-search path does the same IEEE double operations); armhf matches in single
# precision (docs/BOARDS.md) and may differ: a build's error must stay within
# 0.005 m of the host's (a changed last bit grows into a different run of the filter).
host=build/src/app/rbpf-slam
if [ -x "$host" ]; then
  "$host" map "$scratch/sim/office.clf" --out "$scratch/host" --particles 8 --seed 1 > /dev/null
  error() {
    local e
    e=$("$host" eval --relations "$scratch/sim/office.relations" "$1" | awk '/translational error/ { print $3 }')
    [[ "$e" =~ ^[0-9]+\.[0-9]+$ ]] || { echo "cross-architecture: no translational error for $1" >&2; return 1; }
    echo "$e"
  }
  e_board=$(error "$scratch/map/trajectory.txt")
  e_host=$(error "$scratch/host/trajectory.txt")
  if cmp -s "$scratch/map/trajectory.txt" "$scratch/host/trajectory.txt"; then
    echo "cross-architecture: $target and the host give identical trajectories ($e_board m)"
  else
    echo "cross-architecture: $target $e_board m, host $e_host m (trajectories differ)"
    awk -v a="$e_board" -v b="$e_host" 'BEGIN { d = a - b; exit !(d <= 0.005 && d >= -0.005) }' ||
      { echo "FAIL: $target maps more than 0.005 m off the host" >&2; exit 1; }
  fi
else
  echo "cross-architecture: no host build at $host to compare with (tools/ci/build.sh)"
fi
phase "done: $deb"
