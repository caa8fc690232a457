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
#     (tools/ci/cross-arch.sh: within 0.001 m). About 28 minutes on 2 cores;
#     RBPF_SKIP_CROSS=1 leaves this step out.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/setup-venv.sh  # the LCM monitor's Python (lcm, numpy, matplotlib) for the e2e test
jobs=$(nproc)

tools/ci/build.sh
ctest --preset default -j "$jobs" --timeout 1500

cmake --preset serial > /dev/null
cmake --build --preset serial -j "$jobs"
ctest --preset serial -j "$jobs" --timeout 600 -LE dataset
tools/ci/check-determinism.sh build/src/app/rbpf-slam build-serial/src/app/rbpf-slam

cmake --preset asan > /dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs" --timeout 900 -LE dataset

if [ "${RBPF_SKIP_CROSS:-0}" != 1 ]; then
  tools/ci/cross-test.sh armhf
  tools/ci/cross-arch.sh
  tools/ci/cross-test.sh aarch64 --build-only
  tools/ci/cross-test.sh atom
fi
