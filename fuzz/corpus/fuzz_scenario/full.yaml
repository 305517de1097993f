mesh: mesh.ply
home: [2.5, 0, 1.8]
mission_end: [35.34, 3, 11.17]
route:
  - [12, 0, 2]
  - [21.48, 0, 3.17]
lidar:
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
best_known:
  cost_m: 27.3
  how: "rrt-rope, 50 seeds"
