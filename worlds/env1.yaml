# Env. 1: a drift from home into a wide flat stope dipping 30 degrees; the return crosses the stope and the whole drift.
# Generated mesh: rope_world --env env1 --seed 1 --out meshes/env1.ply
mesh: ../meshes/env1.ply
home: [2.5, 0, 1.8]
mission_end: [35.34, 3, 11.17]
route:
  - [12, 0, 2]
  - [21.48, 0, 3.17]
  - [26.68, -4.5, 6.17]
  - [31.87, 4.5, 9.17]
  - [37.94, -4, 12.67]
  - [37.94, 4, 12.67]
lidar:
  # Spin axis horizontal (tilt 90), the mount turning about the vertical: the OS1's +-16.6 deg
  # fan is a vertical plane through the UAV, so it sees straight up and down, and half a turn of
  # the mount (1 s at 0.5 Hz) sweeps that plane over every direction. An upright or 45 deg mount
  # leaves a blind cone above and below the UAV (unknown space under it after a descent).
  preset: os1-64
  mount_tilt_deg: 90
  mount_spin_rate_hz: 0.5
  noise_sigma_m: 0.01
  dropout_probability: 0.0
uav:
  radius_m: 0.4
  safety_margin_m: 0.2
  speed_mps: 1.5
  max_speed_mps: 2.0
  max_accel_mps2: 1.0
map:
  resolution_m: 0.2
  unknown_is_blocked: true
  max_clear_range_m: 20
planner:
  delta_m: 0.6
  seed: 1
  time_limit_s: 5
