rope_add_test(sim_cli_test SOURCES cli_test.cc DEPS rope::sim)
rope_add_test(sim_atomic_file_test SOURCES atomic_file_test.cc DEPS rope::sim)
rope_add_test(sim_run_stamp_test SOURCES run_stamp_test.cc DEPS rope::sim)
rope_add_test(sim_ompl_benchmark_log_test SOURCES ompl_benchmark_log_test.cc DEPS rope::sim)
rope_add_test(sim_experiment_test SOURCES experiment_test.cc DEPS rope::sim)

# --- worlds ------------------------------------------------------------------------------------
rope_add_test(sim_mesh_world_test SOURCES mesh_world_test.cc DEPS rope::sim)
rope_add_test(sim_free_space_test SOURCES free_space_test.cc DEPS rope::sim)
rope_add_test(sim_mesh_test SOURCES mesh_test.cc DEPS rope::sim)
rope_add_test(sim_mesh_import_test SOURCES mesh_import_test.cc
  DEPS rope::sim nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_import_test rope_mesh)
rope_add_test(sim_isolated_call_test SOURCES isolated_call_test.cc DEPS rope::sim)
rope_add_test(sim_winding_number_test SOURCES winding_number_test.cc DEPS rope::sim)
rope_add_test(sim_mesh_options_test SOURCES mesh_options_test.cc DEPS rope::sim)
rope_add_test(sim_mesh_inspection_test SOURCES mesh_inspection_test.cc
  DEPS rope::sim nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_inspection_test rope_mesh)
rope_add_test(sim_mesh_up_axis_test SOURCES mesh_up_axis_test.cc
  DEPS rope::sim_worldgen nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_up_axis_test rope_mesh)
rope_add_test(sim_worlds_test SOURCES worlds_test.cc DEPS rope::sim)
rope_add_test(sim_scenario_test SOURCES scenario_test.cc DEPS rope::sim)
rope_add_test(sim_scenario_check_test SOURCES scenario_check_test.cc DEPS rope::sim)
rope_add_test(sim_scenario_proposal_test SOURCES scenario_proposal_test.cc DEPS rope::sim)
rope_add_test(sim_grid_path_test SOURCES grid_path_test.cc DEPS rope::sim)
rope_add_test(sim_world_generator_test SOURCES world_generator_test.cc DEPS rope::sim_worldgen)
add_dependencies(sim_world_generator_test rope_world)
rope_add_test(sim_mesh_defects_test SOURCES mesh_defects_test.cc
  DEPS rope::sim_worldgen nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_defects_test rope_world)

# --- perception --------------------------------------------------------------------------------
rope_add_test(sim_lidar_test SOURCES lidar_test.cc DEPS rope::sim rope_dep::bullet TIMEOUT 120)
rope_add_test(sim_planning_map_test SOURCES planning_map_test.cc DEPS rope::sim TIMEOUT 120)
# The collision-checker conformance suite (planner/test/checker_conformance.h) on the
# PlanningMap and on the ground-truth MeshWorld seen as a checker.
rope_add_test(sim_collision_checker_conformance_test SOURCES collision_checker_conformance_test.cc
  DEPS rope::sim TIMEOUT 300)
target_include_directories(sim_collision_checker_conformance_test
  PRIVATE ${PROJECT_SOURCE_DIR}/planner/test)
rope_add_test(sim_octree_file_test SOURCES octree_file_test.cc DEPS rope::sim)
rope_add_test(sim_mapper_test SOURCES mapper_test.cc DEPS rope::sim rope_dep::bullet TIMEOUT 120)
rope_add_test(sim_cloud_test SOURCES cloud_test.cc DEPS rope::sim_cloud rope_dep::bullet TIMEOUT 120)
rope_add_test(sim_explorer_test SOURCES explorer_test.cc DEPS rope::sim TIMEOUT 300)
rope_add_test(sim_perception_cli_test SOURCES perception_cli_test.cc
  DEPS rope::sim nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(sim_perception_cli_test rope_scan rope_map)

# --- flight (lead) -----------------------------------------------------------------------------
rope_add_test(sim_path_follower_test SOURCES path_follower_test.cc DEPS rope::sim)
rope_add_test(sim_flight_faults_test SOURCES flight_faults_test.cc DEPS rope::sim TIMEOUT 900)
rope_add_test(sim_flight_left_region_test SOURCES flight_left_region_test.cc DEPS rope::sim TIMEOUT 600)
rope_add_test(sim_flight_progress_test SOURCES flight_progress_test.cc DEPS rope::sim TIMEOUT 600)

# --- planning ----------------------------------------------------------------------------------
rope_add_test(sim_rope_plan_test SOURCES rope_plan_test.cc
  DEPS rope::sim nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(sim_rope_plan_test rope_plan)
