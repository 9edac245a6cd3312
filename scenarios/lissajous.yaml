# Paper Table 4, Lissajous curve, no wind. The paper does not give its curve; ours is fixed:
# x = 5 sin(0.2 t), y = 5 sin(0.4 t), z = 0 m.
name: lissajous
description: Lissajous x = 5 sin(0.2 t), y = 5 sin(0.4 t), no wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: lissajous
  center: [0.0, 0.0, 0.0]
  amplitude: [5.0, 5.0]
  frequency: [0.2, 0.4]
  climb_rate: 0.0
  heading_deg: 0.0
wind: {enabled: false}
sensors: {noise: true}
