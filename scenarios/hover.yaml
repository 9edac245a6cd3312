# Paper Table 4, hover, no wind: hold (0, 0, 0) m for 120 s with sensor noise on.
name: hover
description: Hover at the origin, no wind, sensor noise on (Table 4).
simulation: {duration: 120.0}
reference:
  kind: hover
  center: [0.0, 0.0, 0.0]
  heading_deg: 0.0
wind: {enabled: false}
sensors: {noise: true}
