# Tests of rope::sim mesh.
rope_add_test(sim_mesh_world_test SOURCES mesh_world_test.cc DEPS rope::sim rope_sim_testing
  CONCURRENCY MeshWorld.ConcurrentQueriesMatchSerial)
rope_add_test(sim_free_space_test SOURCES free_space_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_mesh_test SOURCES mesh_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_mesh_import_test SOURCES mesh_import_test.cc
  DEPS rope::sim rope_sim_testing nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_import_test rope_mesh)
rope_add_test(sim_winding_number_test SOURCES winding_number_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_mesh_options_test SOURCES mesh_options_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_mesh_inspection_test SOURCES mesh_inspection_test.cc
  DEPS rope::sim rope_sim_testing nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_inspection_test rope_mesh)
rope_add_test(sim_mesh_up_axis_test SOURCES mesh_up_axis_test.cc
  DEPS rope::sim_worldgen rope_sim_testing nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_up_axis_test rope_mesh)
rope_add_test(sim_grid_path_test SOURCES grid_path_test.cc DEPS rope::sim rope_sim_testing)
