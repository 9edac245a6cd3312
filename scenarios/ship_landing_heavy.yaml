# The Table 5 mission flown by a 100 kg quadrotor with physically credible mass properties:
# J = diag(14, 14, 28) kg m^2 (half the mass on a ring at the 0.75 m arms; the paper's 0.1 and
# 0.01 are 100x and 2000x smaller) and a 0.1 s rotor lag, with gains from
#   mjlander tune scenarios/ship_landing.yaml --set "vehicle.inertia=[14, 14, 28]" \
#     --set vehicle.motor_time_constant=0.1 --set controller.derivative_filter=10 \
#     --seeds 2 --out scenarios/gains/heavy.yaml
include: [ship_landing.yaml, gains/heavy.yaml]
name: ship_landing_heavy
description: Table 5 landing with J = diag(14, 14, 28) kg m^2 and a 0.1 s motor lag, tuned gains.
vehicle:
  inertia: [14.0, 14.0, 28.0]      # kg m^2
  motor_time_constant: 0.1         # s
controller:
  profile: mjlander
  derivative_filter: 10.0          # rad/s: the big derivative gains would pass the noise through
  # rad/s: with loops this slow (attitude crossover 2.2 rad/s) the x, y integrators take minutes
  # to cancel the 10-20 m/s wind and wind up over the approach; the observer cancels the drag in
  # about a second and replaces them
  disturbance_observer: 3.0
landing:
  # gusts still move the slow vehicle 0.2-0.4 m: below the decision height (abort_height, 3 m)
  # go around rather than touch down more than 0.45 m off the spot, and try again
  decision_error: 0.45             # m
  max_go_arounds: 8
