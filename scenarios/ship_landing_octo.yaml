# The sea state 5 landing (ship_landing_ss5.yaml) flown by an octocopter: eight rotors in an X
# (vehicle.frame.layout octo_x: mjlander.vehicle.frame), no rudders, the Table 1 mass, inertia
# and rotor constants on arms of 1.3 m (our choice: the 0.5 m rotors' tips meet at 1.3 m
# between neighbours, 2 x 1.3 sin 22.5 deg = 1.0 m), the paper's legs.
include: ship_landing_ss5.yaml
name: ship_landing_octo
description: The sea state 5 landing flown by an octocopter (eight rotors in an X, no rudders).
vehicle:
  arm_length: 1.3
  frame:
    layout: octo_x
