#!/usr/bin/env bash
# The README test command: build and run the whole test suite with ctest.
# The benchmark-log tests run when ../shared/datasets (or $RBPF_DATASETS)
# holds the logs, and are skipped with a message otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
ctest --preset default -j "$(nproc)" --timeout 1200
