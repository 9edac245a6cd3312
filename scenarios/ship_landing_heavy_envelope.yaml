# The heavy vehicle's operating envelope (mjlander envelope; docs/air.md): the vehicle, gains and
# landing settings of ship_landing_heavy in the envelope's sea, course, wind and descent
# (ship_landing_envelope), its torque observer and bound on the demand's rate; the heavy vehicle's
# own gains (gains/heavy.yaml, included last), not the Table 5 vehicle's attitude gains.
include: [ship_landing_heavy.yaml, ship_landing_envelope.yaml, gains/heavy.yaml]
name: ship_landing_heavy_envelope
description: The heavy vehicle's landing in sea state 4 on a steady course, in wind over deck.
