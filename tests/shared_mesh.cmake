# A public mine mesh as published (meshes/README.md), read from the shared meshes beside the
# project (never copied into it), flown with only the options of its scenario:
# `rope_mesh inspect` names what is wrong with the file, `rope_scenario check` passes the scenario,
# and `rope_fly` lands home with no contact with the true mesh, no exit through an opening, and no
# free space mapped outside the scenario's region, crediting the mesh (metrics.json's mesh_credit).
#   cmake -DROPE_MESH=... -DROPE_SCENARIO=... -DROPE_FLY=... -DSHARED_DIR=... -DMESH_NAME=...
#         -DWORLD=... -DOUT=... -DFINDING=<text the inspection must contain>
#         [-DSCENARIO_SHARED_DIR=...] -P shared_mesh.cmake
# SHARED_DIR is the folder that holds meshes/ (ROPE_SHARED_DIR, by default ../shared beside the
# source tree); the environment variable ROPE_SHARED_DIR, when set, wins, so that a run by hand
# can point it elsewhere (ROPE_SHARED_DIR=/nowhere ctest -R shared_mesh shows the skip). MESH_NAME
# is the file's path under meshes/. Without SHARED_DIR/meshes the script prints
# "skipped: ../shared/meshes not present" (the test's SKIP_REGULAR_EXPRESSION) and stops. The
# committed scenario names the mesh relative to itself; it is flown as it is when SHARED_DIR is
# SCENARIO_SHARED_DIR (where the committed scenarios look, and then it must name that very file),
# else as a copy in OUT whose `mesh:` is the file in SHARED_DIR.
foreach(v ROPE_MESH ROPE_SCENARIO ROPE_FLY SHARED_DIR MESH_NAME WORLD OUT FINDING)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "shared_mesh.cmake: -D${v}=... is required")
  endif()
endforeach()
include("${CMAKE_CURRENT_LIST_DIR}/mesh_flight.cmake")  # rope_shared_mesh_or_skip
rope_shared_mesh_or_skip("${MESH_NAME}")

# The mesh the committed scenario names, resolved as rope::sim::loadScenario does (relative to
# the scenario file).
file(STRINGS "${WORLD}" mesh_line REGEX "^mesh:")
string(REGEX REPLACE "^mesh:[ ]*([^ #]+).*$" "\\1" named "${mesh_line}")
get_filename_component(world_dir "${WORLD}" DIRECTORY)
get_filename_component(named "${named}" ABSOLUTE BASE_DIR "${world_dir}")
set(scenario_shared "")
if(DEFINED SCENARIO_SHARED_DIR)
  get_filename_component(scenario_shared "${SCENARIO_SHARED_DIR}" ABSOLUTE)
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
if(SHARED_DIR STREQUAL scenario_shared)
  if(NOT named STREQUAL MESH)
    message(FATAL_ERROR "${WORLD} names the mesh ${named}, not ${MESH}")
  endif()
elseif(NOT named STREQUAL MESH)
  file(READ "${WORLD}" text)
  string(REGEX REPLACE "\nmesh:[^\n]*" "\nmesh: ${MESH}" text "${text}")
  get_filename_component(world_name "${WORLD}" NAME)
  set(WORLD "${OUT}/${world_name}")
  file(WRITE "${WORLD}" "${text}")
  message(STATUS "flying ${WORLD}: the scenario with mesh ${MESH}")
endif()

execute_process(COMMAND "${ROPE_MESH}" inspect "${MESH}" --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE inspection ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rope_mesh inspect ${MESH} exited ${rc}: ${err}")
endif()
string(JSON findings ERROR_VARIABLE json_err LENGTH "${inspection}" findings)
if(json_err OR findings EQUAL 0)
  message(FATAL_ERROR "rope_mesh inspect ${MESH}: no findings on a mesh that has faults (${json_err})")
endif()
string(FIND "${inspection}" "${FINDING}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "rope_mesh inspect ${MESH}: the findings do not say '${FINDING}':\n${inspection}")
endif()

execute_process(COMMAND "${ROPE_SCENARIO}" check "${WORLD}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rope_scenario check ${WORLD} exited ${rc}:\n${out}${err}")
endif()

execute_process(COMMAND "${ROPE_FLY}" --world "${WORLD}" --no-render --out "${OUT}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rope_fly --world ${WORLD} exited ${rc}:\n${out}${err}")
endif()
file(READ "${OUT}/metrics.json" metrics)
string(JSON success GET "${metrics}" success)
string(JSON contacts GET "${metrics}" collisions)
string(JSON left GET "${metrics}" left_region)
string(JSON outside GET "${metrics}" map free_outside_region_m3)
string(JSON rtf GET "${metrics}" real_time_factor)
message(STATUS "${WORLD}: success ${success}, contacts ${contacts}, left_region ${left}, "
               "free outside the region ${outside} m^3, ${rtf}x real time")
if(NOT success OR NOT contacts EQUAL 0 OR NOT left EQUAL 0)
  message(FATAL_ERROR "${WORLD}: success ${success}, contacts ${contacts}, left_region ${left}")
endif()
if(NOT outside EQUAL 0)
  message(FATAL_ERROR "${WORLD}: ${outside} m^3 of free space mapped outside the region")
endif()
# The credit its renders carry (meshes/README.md's credits table): the row of this very file.
string(JSON credit ERROR_VARIABLE json_err GET "${metrics}" mesh_credit)
if(json_err OR NOT credit MATCHES "\\(${MESH_NAME}\\), .+, .+$")
  message(FATAL_ERROR "${WORLD}: metrics.json has no mesh_credit for ${MESH_NAME} (${json_err})")
endif()
message(STATUS "credited: ${credit}")
