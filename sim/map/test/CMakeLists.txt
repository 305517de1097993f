# Tests of rope::sim map.
rope_add_test(sim_planning_map_test SOURCES planning_map_test.cc DEPS rope::sim rope_sim_testing TIMEOUT 120
  CONCURRENCY PlanningMapThreads.*)
# The collision-checker conformance suite (planner/test/checker_conformance.h) on the
# PlanningMap and on the ground-truth MeshWorld seen as a checker.
rope_add_test(sim_collision_checker_conformance_test SOURCES collision_checker_conformance_test.cc
  DEPS rope::sim rope_sim_testing TIMEOUT 300
  CONCURRENCY SimCheckers/CheckerConformance.AnswersAreTheSameFromTwoThreads/*)
target_include_directories(sim_collision_checker_conformance_test
  PRIVATE ${PROJECT_SOURCE_DIR}/planner/test)
rope_add_test(sim_octree_file_test SOURCES octree_file_test.cc DEPS rope::sim rope_sim_testing)
rope_add_test(sim_mapper_test SOURCES mapper_test.cc DEPS rope::sim rope_sim_testing rope_dep::bullet TIMEOUT 120
  CONCURRENCY Mapper.IdenticalWhateverTheThreadCount Mapper.FreeSpaceIsClearedOnlyInsideTheRegion)
rope_add_test(sim_rope_plan_test SOURCES rope_plan_test.cc
  DEPS rope::sim rope_sim_testing nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(sim_rope_plan_test rope_plan)
