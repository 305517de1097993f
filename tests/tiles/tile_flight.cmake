# One DARPA SubT cave tile (ROPE_SHARED_DIR/meshes/subt-tiles, its README there) flown as a new
# user would from the project's README, with nothing but what the tools suggest:
# `rope_mesh inspect TILE --json` gives the mesh options and the region (its `suggested`),
# `rope_scenario propose` writes a scenario with them, `rope_scenario check` passes it and
# `rope_fly --no-render` lands home with no contact and no exit from the region. The test reports
# the route, the free space mapped outside the region, the real-time factor and (with ROPE_TIME,
# GNU time) the flight's peak RSS. Each step's log is in OUT/<step>.log.
#   cmake -DROPE_MESH=... -DROPE_SCENARIO=... -DROPE_FLY=... -DSHARED_DIR=... -DTILE=3way.obj
#         -DOUT=<folder> [-DROPE_TIME=/usr/bin/time] [-DLARGE=1] -P tile_flight.cmake
# Without SHARED_DIR/meshes (ROPE_SHARED_DIR in the environment wins) it prints
# "skipped: ../shared/meshes not present" and stops.
cmake_minimum_required(VERSION 3.19)  # string(JSON)
foreach(v ROPE_MESH ROPE_SCENARIO ROPE_FLY SHARED_DIR TILE OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "tile_flight.cmake: -D${v}=... is required")
  endif()
endforeach()
include("${CMAKE_CURRENT_LIST_DIR}/../mesh_flight.cmake")
rope_shared_mesh_or_skip("subt-tiles/${TILE}")
# A large tile (-DLARGE=1: minutes of flight and gigabytes of map) flies only when asked.
if(LARGE AND NOT "$ENV{ROPE_LARGE_TILES}" STREQUAL "1")
  message(STATUS "skipped: a large tile; set ROPE_LARGE_TILES=1 to fly it")
  return()
endif()
set(tag "SubT tile ${TILE}")
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

# 1. What inspect finds and suggests.
rope_step(inspect "${ROPE_MESH}" inspect "${MESH}" --json)
set(inspection "${out}")
rope_inspect_findings("${inspection}" findings)
message(STATUS "${tag}: inspect findings:${findings}")
string(JSON extents GET "${inspection}" extents_m)
string(REGEX REPLACE "[ \n]+" " " extents "${extents}")
string(JSON options ERROR_VARIABLE no_options GET "${inspection}" suggested mesh_options)
set(flags "")
if(NOT no_options)
  foreach(pair IN LISTS ROPE_MESH_OPTION_FLAGS)
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 key)
    list(GET pair 1 flag)
    string(JSON v ERROR_VARIABLE missing GET "${options}" ${key})
    if(NOT missing)
      list(APPEND flags ${flag} ${v})
    endif()
  endforeach()
  string(JSON size ERROR_VARIABLE no_size GET "${options}" min_component_size_m)
  if(NOT no_size)
    message(STATUS "${tag}: inspect suggests min_component_size_m ${size}: propose has no flag for it")
  endif()
endif()
string(JSON region ERROR_VARIABLE no_region GET "${inspection}" suggested region)
if(no_region)
  message(STATUS "${tag}: inspect suggests no region (the tile's open ends stay open)")
else()
  rope_region_flags("${region}" flags)
endif()
string(REPLACE ";" " " flags_text "${flags}")
message(STATUS "${tag}: mesh extents ${extents} m; propose flags: ${flags_text}")

# 2-4. Propose, check, fly.
set(scenario "${OUT}/tile.yaml")
rope_step(propose "${ROPE_SCENARIO}" propose "${MESH}" --out "${scenario}" ${flags})
foreach(line home mission_end route region)
  if(out MATCHES "\n${line}: ([^\n]*)")
    message(STATUS "${tag}: proposed ${line}: ${CMAKE_MATCH_1}")
  endif()
endforeach()
rope_step(check "${ROPE_SCENARIO}" check "${scenario}")
if(out MATCHES "\nfree space: ([^\n]*)")
  message(STATUS "${tag}: check: free space: ${CMAKE_MATCH_1}")
endif()
rope_fly_checked("${scenario}" "${OUT}/fly")
message(STATUS "${tag}: PASS")
