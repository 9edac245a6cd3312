#!/usr/bin/env bash
# The main job: install (scripts/setup.sh), then land on the ship of the paper's Table 5 and
# write the touchdown report, the time series, the resolved config, a video of the last 40 s and
# the figures to renders/ship_landing/ (--force: replacing what an earlier run wrote there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT=renders/ship_landing
.venv/bin/mjlander land scenarios/ship_landing.yaml --seed "${SEED:-3}" --out "$OUT" \
  --plots "$OUT" --video "$OUT/landing.mp4" --start 100 --force "$@"
