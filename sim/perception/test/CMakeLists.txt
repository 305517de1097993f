# Tests of rope::sim perception.
rope_add_test(sim_lidar_test SOURCES lidar_test.cc DEPS rope::sim rope_sim_testing rope_dep::bullet TIMEOUT 120
  CONCURRENCY LidarDeterminism.BitIdenticalAcrossThreadCounts)
rope_add_test(sim_cloud_test SOURCES cloud_test.cc DEPS rope::sim_cloud rope_sim_testing rope_dep::bullet TIMEOUT 120)
rope_add_test(sim_perception_cli_test SOURCES perception_cli_test.cc
  DEPS rope::sim rope_sim_testing nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(sim_perception_cli_test rope_scan rope_map)
