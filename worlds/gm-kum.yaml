# GM-KUM: a magnesite mine's drifts (about 110 x 36 x 8 m), as published by LTU-RAI's
# PERSEPHONE-WORLDS (CC BY 4.0; source and credit in meshes/README.md), read from the shared
# meshes beside the project (../shared/meshes/, not committed here). The file is an STL soup:
# open (258 boundary and 7 non-manifold edges once its corners are welded) and inside out (its
# triangles face the rock). `rope_mesh inspect ../shared/meshes/GM-KUM.stl` says so and proposes
# the blocks below. Home is at the west end of the main drift; the route follows the drift east,
# rising, then turns north up the branch at x = 80 m to mission_end.
mesh: ../../shared/meshes/GM-KUM.stl   # relative to this file
mesh_options:
  flip_winding: auto   # inside out: turned round, decided by the winding number at the points below
region:                # the mesh bounds: rays out of the open drift ends clear nothing beyond them
  min: [-13.3, -6.0, -0.5]
  max: [96.6, 30.0, 8.0]
home: [-8, -0.5, 3]
mission_end: [89, 18.5, 4.5]
route:
  - [10, -0.5, 3]
  - [30, -0.5, 3]
  - [50, -0.7, 2.8]
  - [70, -0.5, 3]
  - [79, -0.5, 3.5]
  - [80.5, 5, 4]
  - [81.5, 10, 4]
  - [83.5, 14, 4.5]
lidar:
  # As env2: spin axis horizontal, the mount turning about the vertical, so the fan sweeps every
  # direction around the UAV in half a mount turn.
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
