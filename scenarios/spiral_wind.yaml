# Paper Table 4, spiral climb in 10-20 m/s gusting wind. Fixed curve:
# x = 5 sin(0.2 t), y = 5 (1 - cos(0.2 t)), z = 0.1 t m.
name: spiral_wind
description: Spiral climb x = 5 sin(0.2 t), y = 5 (1 - cos(0.2 t)), z = 0.1 t, 10-20 m/s gusting wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: spiral
  center: [0.0, 0.0, 0.0]
  radius: 5.0
  angular_rate: 0.2
  climb_rate: 0.1
  heading_deg: 0.0
wind: {enabled: true, min: 10.0, max: 20.0, gust_fraction: 0.2, gust_sample_time: 0.1}
sensors: {noise: true}
