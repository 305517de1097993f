mesh: ./mesh.ply
home: [0, 0, 1]
mission_end: [1e1, -2.5e0, 0x10]
lidar: {preset: vlp-16, mount_tilt_deg: 0, noise_sigma_m: 0, dropout_probability: 1}
uav: {radius_m: 0.3, safety_margin_m: 0, speed_mps: 1, max_speed_mps: 1, max_accel_mps2: 2}
map: {resolution_m: 0.1, unknown_is_blocked: false, max_clear_range_m: 5}
planner: {delta_m: 0.05, seed: 18446744073709551615, time_limit_s: 0.5}
