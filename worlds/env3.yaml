# Env. 3: an indoor hall of 3 x 2 rooms with doorways and columns.
# Generated mesh: rope_world --env env3 --seed 1 --out meshes/env3.ply
mesh: ../meshes/env3.ply
home: [2, 2, 1.4]
mission_end: [30, 4, 1.4]
route:
  - [3, 7.4, 1.4]
  - [11.4, 7.4, 1.4]
  - [13.6, 7.4, 1.4]
  - [13.6, 9.4, 1.4]
  - [13.6, 12, 1.4]
  - [20, 17.6, 1.4]
  - [23.2, 17.6, 1.4]
  - [26, 17.6, 1.4]
  - [32.6, 17.6, 1.4]
  - [32.6, 9.4, 1.4]
  - [32.6, 7, 1.4]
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
  # The doors and columns give several corridors home, and a rope keeps the one its first path
  # took: the default rrt-rope sees the columns its taut path wraps and then runs 3 restarts and
  # the paper's Sec. VI continuation (docs/planners.md). Flights, seeds 1-6, first return plan:
  # 45.05-45.54 m, every one landed with 0 contacts.
  name: rrt-rope
  delta_m: 0.6
  seed: 1
  time_limit_s: 5
