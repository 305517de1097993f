# The rope_* binaries that need the simulation. Each lands in <build>/bin.

# --- worlds ------------------------------------------------------------------------------------
rope_add_executable(rope_world SOURCES rope_world.cc DEPS rope::sim_worldgen CLI11::CLI11)

# --- perception --------------------------------------------------------------------------------

# --- planning ----------------------------------------------------------------------------------
rope_add_executable(rope_plan SOURCES rope_plan.cc
  DEPS rope::sim rope::planner_ompl CLI11::CLI11 nlohmann_json::nlohmann_json)
rope_add_executable(rope_bench_planner SOURCES rope_bench_planner.cc
  DEPS rope::sim rope::planner_ompl CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(rope_bench_planner PRIVATE ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
