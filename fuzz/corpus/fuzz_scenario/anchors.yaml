mesh: mesh.ply
home: &p [1, 2, 3]
mission_end: *p
route: [*p, [4, 5, 6]]
lidar: &l
  preset: os1-128
  mount_tilt_deg: 45
  noise_sigma_m: .nan
  dropout_probability: 0.5
uav: {radius_m: 0.4, safety_margin_m: 0.2, speed_mps: 1.5, max_speed_mps: 2.0, max_accel_mps2: 1.0}
map: {resolution_m: 0.2, unknown_is_blocked: yes, max_clear_range_m: 20}
planner: {delta_m: 0.6, seed: 1, time_limit_s: 5}
