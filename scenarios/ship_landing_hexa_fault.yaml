# A hexacopter's sea state 5 landing (ship_landing_hexa.yaml) with rotor 1 (30 deg off the
# nose, to port) dead at 90 s, on the approach: the fault detected at once and the allocation
# re-planned on the five rotors left (mjlander.vehicle.faults). The hexacopter is spun P P N N P
# N (vehicle.frame.layout hexa_ppnnpn), the layout that keeps control with a rotor gone; the
# alternating hexa_x cannot (--set vehicle.frame.layout=hexa_x: it tumbles). Monte Carlo over
# fault times: --set "faults.time_range=[0,120]".
include: ship_landing_hexa.yaml
name: ship_landing_hexa_fault
description: A fault-tolerant hexacopter's sea state 5 landing with rotor 1 dead on the approach.
vehicle:
  frame:
    layout: hexa_ppnnpn
faults:
  rotor: 1
  time: 90.0
  thrust: 0.0
  detected: true
