# The env2 stope 200 m deep, for growth of planning cost with path length.
# Generated mesh: rope_world --env stope-depth-200 --seed 1 --out meshes/stope-depth-200.ply
mesh: ../meshes/stope-depth-200.ply
home: [12.5, 0, 195.5]
mission_end: [0.5, -0.5, 3.5]
route:
  - [8, 0, 195.5]
  - [2, 0, 194]
  - [3.5, 0, 190]
  - [-1.77, 3.02, 182]
  - [-1.72, -3.05, 174]
  - [3.5, 0.06, 166]
  - [-1.82, 2.99, 158]
  - [-1.66, -3.08, 150]
  - [3.5, 0.12, 142]
  - [-1.87, 2.96, 134]
  - [-1.61, -3.11, 126]
  - [3.5, 0.18, 118]
  - [-1.92, 2.93, 110]
  - [-1.56, -3.13, 102]
  - [3.49, 0.24, 94]
  - [-1.97, 2.9, 86]
  - [-1.51, -3.16, 78]
  - [3.49, 0.29, 70]
  - [-2.01, 2.86, 62]
  - [-1.45, -3.18, 54]
  - [3.48, 0.35, 46]
  - [-2.06, 2.83, 38]
  - [-1.4, -3.21, 30]
  - [3.48, 0.41, 22]
  - [-2.11, 2.79, 14]
  - [-1.35, -3.23, 6]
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
