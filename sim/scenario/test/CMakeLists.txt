# Tests of rope::sim scenario.
rope_add_test(sim_worlds_test SOURCES worlds_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_scenario_test SOURCES scenario_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_scenario_check_test SOURCES scenario_check_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_scenario_proposal_test SOURCES scenario_proposal_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_world_generator_test SOURCES world_generator_test.cc DEPS rope::sim_worldgen rope_sim_testing)
add_dependencies(sim_world_generator_test rope_world)
rope_add_test(sim_mesh_defects_test SOURCES mesh_defects_test.cc
  DEPS rope::sim_worldgen rope_sim_testing nlohmann_json::nlohmann_json)
add_dependencies(sim_mesh_defects_test rope_world)
