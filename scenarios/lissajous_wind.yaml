# Paper Table 4, Lissajous curve in 10-20 m/s gusting wind. The paper does not give its curve; ours is fixed:
# x = 5 sin(0.2 t), y = 5 sin(0.4 t), z = 0 m.
name: lissajous_wind
description: Lissajous x = 5 sin(0.2 t), y = 5 sin(0.4 t), 10-20 m/s gusting wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: lissajous
  center: [0.0, 0.0, 0.0]
  amplitude: [5.0, 5.0]
  frequency: [0.2, 0.4]
  climb_rate: 0.0
  heading_deg: 0.0
wind: {enabled: true, min: 10.0, max: 20.0, gust_fraction: 0.2, gust_sample_time: 0.1}
sensors: {noise: true}
