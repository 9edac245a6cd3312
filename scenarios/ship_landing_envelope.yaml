# The operating envelope's scenario (mjlander envelope; docs/air.md): the Table 5 mission in sea
# state 4 with the ship holding its course (300 deg, 15 m/s: a SHOL is drawn for a steady
# course), the deck-motion predictor's descent, and the wind given over the deck: a mean wind over
# the sea (log profile, reference height 10 m) with Dryden turbulence, the hangar's airwake and
# the deck's ground effect. The envelope command sets the wind over deck's speed and direction
# per cell.
#
# The controller is the mjlander cascade with pitch and roll loops designed for the airwake's
# rotor-to-rotor gradient (docs/air.md). Each hub meets its own downwash, and in the roof's shear
# layer a tilt lowers one hub into stronger downwash than the other: a destabilising stiffness of
# 2 L^2 T k_w dw/dz, about 3 N m/rad at 15 m/s and 8 N m/rad at 35 m/s over the spot, against
# the paper's 0.324 N m/rad and the tuned 2.9 (either tumbles there). kp 25 N m/rad (3x the 35 m/s
# stiffness) and kd 2.8 N m s/rad give omega_n 16 rad/s and damping 0.89 at J = 0.1 kg m^2, a gain
# margin of 5 with the 31 rad/s angle filter and the 10 ms period; the torque observer cancels the
# steady part of the gradient's torque, and the demand's rate fed forward is bounded so that the
# approach's first step (its demand jumps to the tilt limit) does not kick the faster loop.
include: ship_landing_ss4.yaml
name: ship_landing_envelope
description: The Table 5 landing in sea state 4 on a steady course, in wind over deck (SHOL).
ship:
  turn_rate_deg: 0.0
wind:
  model: dryden
  relative_to: ship
  speed: 15.0                 # m/s over the deck, at 10 m above the sea
  direction_deg: 0.0          # off the bow, positive from starboard
  sea_level: -26.3            # m: the deck (-20 m) 6.3 m above the waterline
controller:
  profile: mjlander
  gains:
    theta: {kp: 25.0, kd: 2.8}     # N m/rad, N m s/rad
    phi: {kp: 25.0, kd: 2.8}
  torque_observer: 8.0             # rad/s
  # N m: twice the gradient's largest torque over the spot (4.7 N m at 35 m/s from ahead); a
  # larger estimate is the small-angle model's error in a large transient, not the airwake
  torque_observer_limit: 10.0
  attitude_rate_limit: 3.0         # rad/s
landing:
  predictor: ar
