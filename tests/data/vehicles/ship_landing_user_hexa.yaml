# The Table 5 landing flown by a user's own vehicle (tests/test_user_vehicle.py, docs/aircraft.md):
# the canted hexacopter of hexa_canted.xml beside this file (its mass, inertia and legs are the
# file's), its rotors' speed limit and size and its drag area (0.4 m^2, our estimate of the
# hub, arms, battery and legs seen side on) the scenario's, its gains from mjlander tune
# (hexa_canted_gains.yaml: the command in its first line). The mjlander profile's feedforward is
# off: with it this vehicle's attitude demands outrun what its rotors can give (docs/aircraft.md).
include: [ship_landing, hexa_canted_gains.yaml]
name: ship_landing_user_hexa
description: The Table 5 landing flown by a user's MJCF hexacopter (canted rotors, 49 kg).
vehicle:
  mjcf: hexa_canted.xml
  omega_max: 200.0
  rotor_radius: 0.45
  area: 0.4
controller: {profile: mjlander, tilt_feedforward: false}
