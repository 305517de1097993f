# Cross-module scenario regressions: worlds flown end to end by rope_fly's library pieces.

# rope_fly on a small analytic room: the happy path and every bad-input case, through the binary.
rope_add_test(fly_cli_test SOURCES fly_cli_test.cc DEPS rope::sim nlohmann_json::nlohmann_json
  TIMEOUT 300)
add_dependencies(fly_cli_test rope_fly)
