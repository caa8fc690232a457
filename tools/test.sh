#!/usr/bin/env bash
# The README test command: build and run the whole test suite.
#  1. the host build (Release, OpenMP): every ctest test; the benchmark-log
#     accuracy tests run when ../shared/datasets (or $RBPF_DATASETS) holds the
#     logs and are skipped with a message otherwise;
#  2. the serial build (-DRBPF_OPENMP=OFF): its tests, and a check that it and
#     the OpenMP build at 1, 2, 3, 4 and 8 threads give identical outputs;
#  3. the ASan + UBSan build: every test but the benchmark logs, no report allowed;
#  4. the boards (docs/BOARDS.md): the armhf (Odroid X2) cross build and its
#     suite under qemu-arm, the Atom (Eee PC, -march=bonnell) build and its
#     suite, both without the benchmark logs, and the aarch64 (Raspberry Pi)
#     build; each packaged .deb maps a short simulated run; and, with the
#     logs, Intel in full by the armhf build under qemu against the host
#     (tools/ci/cross-arch.sh: within 0.001 m). RBPF_SKIP_CROSS=1 leaves this
#     step out.
# Each step prints its start time ("== test.sh: ..."). What later steps fetch
# from the network (the Python venv, the cross compilers, qemu, the target
# sysroots) is fetched while the host build compiles. The builds share the
# compiler cache (ccache, see CMakeLists.txt): the serial build compiles only
# the OpenMP code anew, and a second clone on the same machine compiles
# nothing that an earlier one compiled.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
step() { echo "== test.sh: $* (at $((SECONDS - start)) s)"; }
jobs=$(nproc)
cross=1
[ "${RBPF_SKIP_CROSS:-0}" = 1 ] && cross=0

step "dependencies"
tools/install-deps.sh
fetch_log=$(mktemp)
trap 'rm -f "$fetch_log"' EXIT
(
  tools/setup-venv.sh  # the LCM monitor's Python (lcm, numpy, matplotlib) for the e2e tests
  if [ "$cross" = 1 ]; then
    tools/install-deps.sh qemu-user file googletest g++-arm-linux-gnueabihf g++-aarch64-linux-gnu
    tools/ci/sysroot.sh armhf
    tools/ci/sysroot.sh arm64
  fi
) > "$fetch_log" 2>&1 &
fetch=$!

step "host build"
tools/ci/build.sh
wait "$fetch" || { cat "$fetch_log"; echo "FAIL: fetching the venv or the cross tools" >&2; exit 1; }
cat "$fetch_log"
step "host tests"
ctest --preset default -j "$jobs" --timeout 1500

step "serial build and tests"
cmake --preset serial > /dev/null
cmake --build --preset serial -j "$jobs"
ctest --preset serial -j "$jobs" --timeout 600 -LE dataset
tools/ci/check-determinism.sh build/src/app/rbpf-slam build-serial/src/app/rbpf-slam

step "ASan + UBSan build and tests"
cmake --preset asan > /dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs" --timeout 900 -LE dataset

if [ "$cross" = 1 ]; then
  step "armhf"
  tools/ci/cross-test.sh armhf
  step "armhf against the host on Intel"
  tools/ci/cross-arch.sh
  step "aarch64"
  tools/ci/cross-test.sh aarch64 --build-only
  step "atom"
  tools/ci/cross-test.sh atom
fi
step "done"
