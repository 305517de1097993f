# Cross-module scenario regressions: worlds flown end to end by rope_fly's library pieces.

# rope_fly on a small analytic room: the happy path and every bad-input case, through the binary.
rope_add_test(fly_cli_test SOURCES fly_cli_test.cc DEPS rope::sim nlohmann_json::nlohmann_json
  TIMEOUT 300)
add_dependencies(fly_cli_test rope_fly)

# env1-3 flown home with fixed seeds: no contact, return cost near the best known, golden renders
# (tests/golden; ROPE_UPDATE_GOLDEN=1 rewrites them).
rope_add_test(fly_regression_test SOURCES fly_regression_test.cc
  DEPS rope_fly_outputs rope::planner_ompl TIMEOUT 900)
target_include_directories(fly_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/render/test)
