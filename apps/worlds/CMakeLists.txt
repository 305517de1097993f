# rope::sim's meshes, generated worlds and scenarios.
rope_add_executable(rope_world SOURCES rope_world.cc
  DEPS rope::sim_worldgen rope_apps_common CLI11::CLI11)
rope_add_executable(rope_scenario SOURCES rope_scenario.cc
  DEPS rope::sim rope_apps_common CLI11::CLI11 nlohmann_json::nlohmann_json)
rope_add_executable(rope_mesh SOURCES rope_mesh.cc
  DEPS rope::sim rope_apps_common CLI11::CLI11 nlohmann_json::nlohmann_json)
