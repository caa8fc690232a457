#!/usr/bin/env bash
# The README test command: build and run the whole test suite.
#  1. the host build (Release, OpenMP): every ctest test; the benchmark-log
#     accuracy tests run when ../shared/datasets (or $RBPF_DATASETS) holds the
#     logs and are skipped with a message otherwise;
#  2. the serial build (-DRBPF_OPENMP=OFF): its tests, and a check that it and
#     the OpenMP build at 1, 2, 3, 4 and 8 threads give identical outputs;
#  3. the ASan + UBSan build: every test but the benchmark logs, no report allowed.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
jobs=$(nproc)

tools/build.sh
ctest --preset default -j "$jobs" --timeout 1500

cmake --preset serial > /dev/null
cmake --build --preset serial -j "$jobs"
ctest --preset serial -j "$jobs" --timeout 600 -LE dataset
tools/check-determinism.sh build/src/app/rbpf-slam build-serial/src/app/rbpf-slam

cmake --preset asan > /dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs" --timeout 900 -LE dataset
