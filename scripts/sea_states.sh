#!/usr/bin/env bash
# Landing success per sea state (README "Landing in irregular seas"): nine Monte Carlo studies,
# sea states 4, 5, 6 x the three descents (landing.predictor), N seeds each (default 200), into
# OUT (default out/sea_states), then the table (mjlander sea-states OUT).
# The committed results: bash scripts/sea_states.sh 200 renders/sea_states --force
set -euo pipefail
cd "$(dirname "$0")/.."
N="${1:-200}"
OUT="${2:-out/sea_states}"
shift $(( $# < 2 ? $# : 2 ))
[ -x .venv/bin/mjlander ] || bash scripts/setup.sh
for ss in 4 5 6; do
  for p in ar sinusoid none; do
    .venv/bin/mjlander montecarlo "ship_landing_ss$ss" --n "$N" --set "landing.predictor=$p" \
      --out "$OUT/${p}_ss$ss" "$@"
  done
done
.venv/bin/mjlander sea-states "$OUT" --force
