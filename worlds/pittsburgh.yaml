# Pittsburgh: an experimental mine's level (about 250 x 330 m), the Gazebo model of ntnu-arl's
# gbplanner_ros (BSD 3-Clause; notice in ../shared/meshes/LICENSE-gbplanner_ros-BSD-3-Clause.txt,
# source in meshes/README.md), read from the shared meshes beside the project (../shared/meshes/,
# not committed here). `rope_mesh inspect ../shared/meshes/pittsburgh_mine.dae` finds its COLLADA
# tag (Y_UP) wrong for its data (Z up: the level comes out 2.75 m thin along y), 4638 triangles
# stored twice (double-sided walls, 6978 non-manifold edges) and no roof. The model is solid walls
# on a floor slab in open space, not a cavity: free space is outside the walls, between the slab
# (z = 0.17 m) and the top of the walls (2.75 m), which the region closes.
mesh: ../../shared/meshes/pittsburgh_mine.dae   # relative to this file
mesh_options:
  up_axis: -y           # undo the Y-up turn of the COLLADA loader: the data is Z up
  flip_winding: auto    # removes the duplicate (double-sided) triangles and orients the rest
  encloses: rock        # solid walls in open space: free space is outside them
region:
  min: [0.0, -327.3, 0.17]
  max: [252.4, 0.0, 2.75]
home: [4.5, -10, 1.45]
mission_end: [90, -97.7, 1.45]
route:
  - [4.5, -97.7, 1.45]
  - [60, -97.7, 1.45]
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
