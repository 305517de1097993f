rope_add_test(planner_collision_checker_test SOURCES collision_checker_test.cc DEPS rope::planner)
rope_add_test(planner_analytic_world_test SOURCES analytic_world_test.cc DEPS rope::planner)
rope_add_test(planner_certify_test SOURCES certify_test.cc DEPS rope::planner)
rope_add_test(planner_nearest_neighbors_test SOURCES nearest_neighbors_test.cc DEPS rope::planner)
rope_add_test(planner_termination_test SOURCES termination_test.cc DEPS rope::planner)
rope_add_test(planner_tree_test SOURCES tree_test.cc DEPS rope::planner)
rope_add_test(planner_rrt_connect_test SOURCES rrt_connect_test.cc DEPS rope::planner)
rope_add_test(planner_rope_shortener_test SOURCES rope_shortener_test.cc DEPS rope::planner)
rope_add_test(planner_rrt_rope_test SOURCES rrt_rope_test.cc DEPS rope::planner)
rope_add_test(planner_rrt_rope_auto_test SOURCES rrt_rope_auto_test.cc DEPS rope::planner)
if(ROPE_BUILD_OMPL)
  rope_add_test(planner_ompl_peer_test SOURCES ompl_peer_test.cc DEPS rope::planner_ompl)
endif()
rope_add_test(planner_rrt_test SOURCES rrt_test.cc DEPS rope::planner)
rope_add_test(planner_rrt_star_test SOURCES rrt_star_test.cc DEPS rope::planner)
rope_add_test(planner_a_star_test SOURCES a_star_test.cc DEPS rope::planner)
rope_add_test(planner_path_shorteners_test SOURCES path_shorteners_test.cc DEPS rope::planner)
# Every planner of rope::planner on drawn worlds, endpoints, deltas and seeds: a certified path or
# a documented failure, never a crash (planner_property_test.cc).
rope_add_test(planner_property_test SOURCES planner_property_test.cc DEPS rope::planner TIMEOUT 300)
# The conformance suite of the collision-checker interface (checker_conformance.h), on the
# planner's checkers and a broken one it must reject; sim/test instantiates it for its checkers.
rope_add_test(planner_collision_checker_conformance_test
  SOURCES collision_checker_conformance_test.cc DEPS rope::planner TIMEOUT 300)
# The default rrt-rope on drawn straight-edge worlds with an exact optimum, 20 seeds each: within
# 0.5% on every seed in one-corridor worlds, the median within 0.5% where pillars and two-gap
# walls make several corridors.
rope_add_test(planner_drawn_straight_edge_test SOURCES drawn_straight_edge_test.cc
  DEPS rope::planner TIMEOUT 300)
# The default rrt-rope on drawn walls with windows (3-D rims), an exact optimum by convex
# minimisation over the windows' faces: within 0.5% on every seed.
rope_add_test(planner_drawn_windows_test SOURCES drawn_windows_test.cc DEPS rope::planner
  TIMEOUT 300)
