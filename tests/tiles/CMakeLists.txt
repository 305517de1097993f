# The DARPA SubT cave tiles (ROPE_SHARED_SUBT_TILES, read from ROPE_SHARED_DIR/meshes/subt-tiles)
# flown with what `rope_mesh inspect` suggests (tile_flight.cmake): shared_tile_<name>, labels
# `tiles` and `shared`, skipped where ../shared/meshes is missing. Big tiles: run them with
#   ctest --test-dir build -L tiles --output-on-failure
find_program(ROPE_GNU_TIME time PATHS /usr/bin NO_DEFAULT_PATH)  # peak RSS of each flight
if(NOT ROPE_GNU_TIME)
  set(ROPE_GNU_TIME "")
endif()
# A tile listed here flies only with ROPE_LARGE_TILES=1. None is now: the 3-way tile (206 x 261
# x 59 m, a 260 m route) flies in about 2 minutes and under 1 GB on two cores with the map range
# that propose writes (map.max_range_m).
set(rope_large_tiles "")
foreach(tile IN LISTS ROPE_SHARED_SUBT_TILES)
  get_filename_component(name ${tile} NAME_WE)
  set(large 0)
  if(name IN_LIST rope_large_tiles)
    set(large 1)
  endif()
  add_test(NAME shared_tile_${name}
    COMMAND ${CMAKE_COMMAND} -DROPE_MESH=$<TARGET_FILE:rope_mesh>
      -DROPE_SCENARIO=$<TARGET_FILE:rope_scenario> -DROPE_FLY=$<TARGET_FILE:rope_fly>
      -DSHARED_DIR=${ROPE_SHARED_DIR} -DTILE=${tile} -DROPE_TIME=${ROPE_GNU_TIME} -DLARGE=${large}
      -DOUT=${PROJECT_BINARY_DIR}/test_output/tiles/${name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tile_flight.cmake)
  set_tests_properties(shared_tile_${name} PROPERTIES TIMEOUT 1800 LABELS "tiles;shared"
    SKIP_REGULAR_EXPRESSION "${rope_shared_mesh_skip};skipped: a large tile")
endforeach()
