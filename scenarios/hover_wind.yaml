# Paper Table 4, hover in 10-20 m/s gusting wind on all three axes, sensor noise on.
name: hover_wind
description: Hover at the origin in 10-20 m/s gusting wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: hover
  center: [0.0, 0.0, 0.0]
  heading_deg: 0.0
wind: {enabled: true, min: 10.0, max: 20.0, gust_fraction: 0.2, gust_sample_time: 0.1}
sensors: {noise: true}
