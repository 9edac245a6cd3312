# Monte Carlo family around the Table 5 landing: every run draws its ship, sea and wind from
# these ranges (from its own seed: `mjlander land ... --seed S` reruns run S exactly).
name: ship_landing_random
description: Table 5 landing with randomised ship speed, heading, turn rate, sea state and wind.
simulation: {duration: 600.0, timestep: 0.001, control_period: 0.01}
controller: {feedforward: true}
wind: {enabled: true, min: 10.0, max: 20.0, gust_fraction: 0.2, gust_sample_time: 0.1}
sensors: {noise: true}
ship:
  start: [500.0, 300.0]
  heading_deg: 300.0
  turn_rate_deg: 2.0
  speed: 15.0
  deck_height: -20.0
  wave_amplitude: 5.0
  wave_frequency: 0.75
  wave_phase: 2.2
landing: {holding_altitude: 20.0, position_tolerance: 1.0, touchdown_speed: 1.0}
randomize:
  ship_speed: [10.0, 18.0]        # m/s
  ship_heading_deg: [0.0, 360.0]
  ship_turn_rate_deg: [-2.0, 2.0] # deg/s
  wave_amplitude: [2.0, 5.0]      # m
  wave_frequency: [0.6, 0.9]      # rad/s
  wave_phase: [0.0, 6.283]        # rad
  wind_max: [10.0, 20.0]          # m/s
