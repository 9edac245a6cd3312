#!/usr/bin/env bash
# Install (scripts/setup.sh), then run the test suite on the CPU with OSMesa rendering, one pytest
# worker per core (pass -n 0 for one process, -m "not slow" for the quick tests only).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL=${MUJOCO_GL:-osmesa}
exec .venv/bin/python -m pytest -q -n auto "$@"
