#!/usr/bin/env bash
# The main job: install (scripts/setup.sh), then land on the ship of the paper's Table 5 and
# write the touchdown report, time series and resolved config to renders/ship_landing/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL=${MUJOCO_GL:-osmesa}
exec .venv/bin/mjlander land scenarios/ship_landing.yaml --seed "${SEED:-3}" --out renders/ship_landing "$@"
