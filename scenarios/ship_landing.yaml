# The paper's ship landing (section 4.4.1, Table 5). The vehicle starts at rest at the origin, at
# the holding altitude (20 m) above the deck's mean height; the ship starts at (500, 300) m.
# World: x north, y west, z up; headings nautical (deg clockwise from north).
name: ship_landing
description: Land on a moving, turning, heaving ship in 10-20 m/s gusting wind (Table 5).
simulation:
  duration: 600.0          # s, the paper's stop time
  timestep: 0.001          # s
  control_period: 0.01     # s, the sensor sample time
controller:
  feedforward: true        # the ship's acceleration into the tilt command
wind: {enabled: true, min: 10.0, max: 20.0, gust_fraction: 0.2, gust_sample_time: 0.1}
sensors:
  noise: true
  position_variance: 0.001     # Table 5
  position_sample_time: 0.01
  angle_variance: 0.0001
  angle_sample_time: 0.01
  translation_cutoff: 13.0     # rad/s, section 4.3
  rotation_cutoff: 31.0
reference:
  heading_mode: fixed
ship:
  start: [500.0, 300.0]        # m
  heading_deg: 300.0
  turn_rate_deg: 2.0           # deg/s
  speed: 15.0                  # m/s
  deck_height: -20.0           # m, mean deck height: the vehicle starts 20 m above it
  wave_amplitude: 5.0          # m
  wave_frequency: 0.75         # rad/s
  wave_phase: 2.2              # rad
  deck_noise: {position_std: 0.02, velocity_std: 0.02, heading_std_deg: 0.1}
landing:
  holding_altitude: 20.0       # m above the deck's mean height
  position_tolerance: 1.0      # m
  touchdown_speed: 1.0         # m/s, target relative touchdown speed
  success:
    max_position_error: 0.5
    max_vertical_speed: 2.0
    max_tilt_deg: 30.0
    settle_within: 5.0
