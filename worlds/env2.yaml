# Env. 2: a classic cylindrical stope, 30 m tall, with drifts at the top; home is in the main drift.
# Generated mesh: rope_world --env env2 --seed 1 --out meshes/env2.ply
mesh: ../meshes/env2.ply
home: [12.5, 0, 25.5]
mission_end: [0.5, -0.5, 3.5]
route:
  - [8, 0, 25.5]
  - [2, 0, 24]
  - [3.5, 0, 20]
  - [-1.77, 3.02, 12]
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
