#!/usr/bin/env bash
# Creates the tools' Python virtual environment at .venv (gitignored) and
# installs tools/requirements.txt into it. Safe to run again: an existing
# .venv is reused and pip only installs what is missing or at another version.
# Usage: tools/setup-venv.sh            then: .venv/bin/python tools/docs/benchmark.py ...
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
    if ! "$PYTHON" -m venv .venv 2>/dev/null; then
        # Debian's python3 lacks ensurepip until python3-venv is installed.
        rm -rf .venv
        apt-get install -y python3-venv > /dev/null
        "$PYTHON" -m venv .venv
    fi
fi
.venv/bin/python -m pip install --quiet --disable-pip-version-check -r tools/requirements.txt
echo "venv ready: $(pwd)/.venv ($(.venv/bin/python --version))"
