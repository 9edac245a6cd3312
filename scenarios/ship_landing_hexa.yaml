# The sea state 5 landing (ship_landing_ss5.yaml) flown by a hexacopter: six rotors in an X
# (vehicle.frame.layout hexa_x: mjlander.vehicle.frame), no rudders (yaw from the rotors'
# drag torque alone), the Table 1 mass, inertia and rotor constants on arms of 1.0 m (our
# choice: the 0.5 m rotors' tips meet at 1.0 m between neighbours), the paper's legs.
include: ship_landing_ss5.yaml
name: ship_landing_hexa
description: The sea state 5 landing flown by a hexacopter (six rotors in an X, no rudders).
vehicle:
  arm_length: 1.0
  frame:
    layout: hexa_x
