# A public mine mesh as published (meshes/README.md), flown with only the options of its scenario
# (issue #9): `rope_mesh inspect` names what is wrong with the file, `rope_scenario check` passes
# the scenario, and `rope_fly` lands home with no contact with the true mesh, no exit through an
# opening, and no free space mapped outside the scenario's region.
#   cmake -DROPE_MESH=... -DROPE_SCENARIO=... -DROPE_FLY=... -DMESH=... -DWORLD=... -DOUT=...
#         -DFINDING=<text the inspection must contain> -P shared_mesh.cmake
foreach(v ROPE_MESH ROPE_SCENARIO ROPE_FLY MESH WORLD OUT FINDING)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "shared_mesh.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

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
