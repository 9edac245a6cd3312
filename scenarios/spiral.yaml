# Paper Table 4, spiral climb, no wind. Fixed curve:
# x = 5 sin(0.2 t), y = 5 (1 - cos(0.2 t)), z = 0.1 t m.
name: spiral
description: Spiral climb x = 5 sin(0.2 t), y = 5 (1 - cos(0.2 t)), z = 0.1 t, no wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: spiral
  center: [0.0, 0.0, 0.0]
  radius: 5.0
  angular_rate: 0.2
  climb_rate: 0.1
  heading_deg: 0.0
wind: {enabled: false}
sensors: {noise: true}
