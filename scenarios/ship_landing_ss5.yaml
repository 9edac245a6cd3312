# The Table 5 mission in sea state 5 (docs/seas.md): the ship heaves, rolls and pitches in an
# irregular JONSWAP sea met head on at first (the waves come from the ship's starting heading,
# 300 deg; it then turns), through the frigate's RAOs; wind as Table 5. Whether it lands well is
# issue 16's question; it must run and report.
include: ship_landing.yaml
name: ship_landing_ss5
description: The Table 5 landing in sea state 5 (JONSWAP, head seas at first, 15 m/s).
ship:
  sea:
    model: spectrum
    sea_state: 5
    wave_direction_deg: 300.0
