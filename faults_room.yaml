mesh: faults_room.ply
home: [1, 4, 2]
mission_end: [11, 4, 2]
route:
  - [3, 1, 2]
  - [9, 1, 2]
lidar:
  preset: vlp-16
  mount_tilt_deg: 90
  mount_spin_rate_hz: 1.0
  noise_sigma_m: 0.0
  dropout_probability: 0.0
uav:
  radius_m: 0.2
  safety_margin_m: 0.15
  speed_mps: 2.0
  max_speed_mps: 2.0
  max_accel_mps2: 2.0
map:
  resolution_m: 0.1
  unknown_is_blocked: true
  max_clear_range_m: 15
planner:
  delta_m: 0.3
  seed: 3
  time_limit_s: 5
