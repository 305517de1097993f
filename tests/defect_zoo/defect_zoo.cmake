# One variant of the defect zoo flown end to end: `rope_world defect` makes the defective mesh and
# its sidecar (<name>.defect.json: the mesh options that undo the defect and the region that
# closes its openings), `rope_mesh inspect` says which options it recommends, `rope_scenario
# propose` writes a scenario with those options and the sidecar's region, `rope_scenario check`
# passes it, and `rope_fly --no-render` lands home with no contact, no exit through an opening and
# no free space mapped outside the region.
#   cmake -DROPE_WORLD=... -DROPE_MESH=... -DROPE_SCENARIO=... -DROPE_FLY=... -DENV=env2
#         -DKIND=roofless [-DSEED=1] [-DOPTIONS=sidecar|inspect] -DOUT=<folder> -P defect_zoo.cmake
#
# OPTIONS=sidecar (the default): where inspect's recommendation and the sidecar disagree, the
# sidecar's option is used (inspect cannot see an untagged unit, for one) and the disagreement is
# printed; it does not fail the run. OPTIONS=inspect: only inspect's options, as a user who
# follows its advice would fly (the region is still the sidecar's).
# Out of the default ctest run: without the environment variable ROPE_DEFECT_ZOO=1 the script
# prints "skipped: set ROPE_DEFECT_ZOO=1" and ctest reports the test as skipped.
cmake_minimum_required(VERSION 3.19)  # string(JSON); if() does not dereference quoted words
foreach(v ROPE_WORLD ROPE_MESH ROPE_SCENARIO ROPE_FLY ENV KIND OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "defect_zoo.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT "$ENV{ROPE_DEFECT_ZOO}" STREQUAL "1")
  message(STATUS "skipped: set ROPE_DEFECT_ZOO=1 to fly the defect zoo")
  return()
endif()
if(NOT DEFINED SEED)
  set(SEED 1)
endif()
if(NOT DEFINED OPTIONS)
  set(OPTIONS sidecar)
endif()
if(NOT OPTIONS MATCHES "^(sidecar|inspect)$")
  message(FATAL_ERROR "defect_zoo.cmake: -DOPTIONS=${OPTIONS}: expected sidecar or inspect")
endif()
set(name "${ENV}-${KIND}")
set(tag "defect zoo ${name}")
if(OPTIONS STREQUAL "inspect")
  string(APPEND tag " (inspect's options only)")
endif()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

include("${CMAKE_CURRENT_LIST_DIR}/../mesh_flight.cmake")  # rope_step, rope_fly_checked

# 1. The mesh and its sidecar.
rope_step(defect "${ROPE_WORLD}" defect --env ${ENV} --kind ${KIND} --seed ${SEED} --out-dir "${OUT}")
file(READ "${OUT}/${name}.defect.json" sidecar)
string(JSON mesh_file GET "${sidecar}" mesh)
set(mesh "${OUT}/${mesh_file}")
string(JSON summary GET "${sidecar}" summary)
message(STATUS "${tag}: ${summary}")

# 2. What inspect recommends, next to what the sidecar expects.
rope_step(inspect "${ROPE_MESH}" inspect "${mesh}" --json)
set(inspection "${out}")
rope_inspect_findings("${inspection}" findings)
message(STATUS "${tag}: inspect findings:${findings}")
string(JSON suggested ERROR_VARIABLE no_suggestion GET "${inspection}" suggested mesh_options)
if(no_suggestion)
  set(suggested "{}")
endif()
string(JSON expected GET "${sidecar}" mesh_options)

# The options for propose: inspect's, then the sidecar's where inspect misses or differs.
set(flags "")
set(disagreements "")
foreach(pair IN LISTS ROPE_MESH_OPTION_FLAGS)
  string(REPLACE "|" ";" pair "${pair}")
  list(GET pair 0 key)
  list(GET pair 1 flag)
  string(JSON want ERROR_VARIABLE no_want GET "${expected}" ${key})
  string(JSON got ERROR_VARIABLE no_got GET "${suggested}" ${key})
  if(no_want AND no_got)
    continue()
  endif()
  if(no_got)
    string(APPEND disagreements " ${key}: inspect none, sidecar ${want};")
    if(OPTIONS STREQUAL "sidecar")
      list(APPEND flags ${flag} ${want})
    endif()
  elseif(no_want)
    string(APPEND disagreements " ${key}: inspect ${got}, sidecar none;")
    list(APPEND flags ${flag} ${got})
  else()
    if(NOT "${got}" STREQUAL "${want}")
      string(APPEND disagreements " ${key}: inspect ${got}, sidecar ${want};")
    endif()
    if(OPTIONS STREQUAL "sidecar")
      list(APPEND flags ${flag} ${want})
    else()
      list(APPEND flags ${flag} ${got})
    endif()
  endif()
endforeach()
string(JSON size ERROR_VARIABLE no_size GET "${suggested}" min_component_size_m)
if(NOT no_size)
  string(APPEND disagreements " min_component_size_m: inspect ${size} (no propose flag);")
endif()
if(disagreements STREQUAL "")
  string(REGEX REPLACE "[ \n]+" " " expected_text "${expected}")
  message(STATUS "${tag}: inspect agrees with the sidecar's options ${expected_text}")
else()
  message(STATUS "${tag}: inspect and the sidecar disagree:${disagreements}")
endif()

# The sidecar's region, as propose's flags: its propose_flags, as the sidecar formats them.
string(JSON nflags LENGTH "${sidecar}" propose_flags)
set(i 0)
while(i LESS nflags)
  math(EXPR j "${i} + 1")
  string(JSON flag GET "${sidecar}" propose_flags ${i})
  string(JSON value GET "${sidecar}" propose_flags ${j})
  if(flag MATCHES "^--(region-min|region-max|floor-z|ceiling-z)$")
    list(APPEND flags ${flag} ${value})
  endif()
  math(EXPR i "${i} + 2")
endwhile()
string(REPLACE ";" " " flags_text "${flags}")
message(STATUS "${tag}: propose flags: ${flags_text}")

# 3-5. Propose, check, fly.
set(scenario "${OUT}/${name}.yaml")
rope_step(propose "${ROPE_SCENARIO}" propose "${mesh}" --out "${scenario}" ${flags})
rope_step(check "${ROPE_SCENARIO}" check "${scenario}")
set(FAIL_OUTSIDE ON)
rope_fly_checked("${scenario}" "${OUT}/fly")
message(STATUS "${tag}: PASS")
