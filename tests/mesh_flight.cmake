# The steps a mesh's end-to-end test shares (included by defect_zoo/defect_zoo.cmake and
# tiles/tile_flight.cmake): run a tool and keep its log, turn inspect's suggestion into propose's
# flags, fly a scenario and read its metrics.json. The including script sets OUT (the test's
# folder), tag (the name its messages start with) and ROPE_FLY.

# inspect's mesh_options keys and the propose flag of each (min_component_size_m has none).
set(ROPE_MESH_OPTION_FLAGS "up_axis|--up-axis" "flip_winding|--flip-winding"
  "scale|--mesh-scale" "min_component_triangles|--min-component-triangles" "encloses|--encloses")

# Runs a step; on a non-zero exit fails the test with the step's name and its last output. The
# step's command line, exit code and output are in OUT/<what>.log; out and err hold its output.
macro(rope_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(WRITE "${OUT}/${what}.log" "${ARGN}\nexit ${rc}\n--- stdout\n${out}\n--- stderr\n${err}")
  if(NOT rc EQUAL 0)
    string(STRIP "${err}" err)
    message(FATAL_ERROR "${tag}: FAIL at ${what} (exit ${rc}): ${err}\n${out}")
  endif()
endmacro()

# The findings of an inspection (rope_mesh inspect --json), one a line, into <var>.
function(rope_inspect_findings inspection var)
  string(JSON n LENGTH "${inspection}" findings)
  set(text "")
  if(n GREATER 0)
    math(EXPR last "${n} - 1")
    foreach(i RANGE ${last})
      string(JSON f GET "${inspection}" findings ${i})
      string(APPEND text "\n    ${f}")
    endforeach()
  endif()
  if(text STREQUAL "")
    set(text " none")
  endif()
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

# A region object (inspect's suggested.region) as propose's flags, appended to the list <var>:
# --region-min/--region-max where all three sides are bounded (inspect writes null for an
# unbounded one), --floor-z/--ceiling-z where given.
function(rope_region_flags region var)
  set(flags ${${var}})
  foreach(corner min max)
    set(xyz "")
    foreach(i 0 1 2)
      string(JSON v ERROR_VARIABLE missing GET "${region}" ${corner} ${i})
      if(missing OR v STREQUAL "null" OR v STREQUAL "")
        set(xyz "")
        break()
      endif()
      list(APPEND xyz ${v})
    endforeach()
    if(NOT xyz STREQUAL "")
      string(REPLACE ";" "," xyz "${xyz}")
      list(APPEND flags --region-${corner} ${xyz})
    endif()
  endforeach()
  foreach(pair "floor_z|--floor-z" "ceiling_z|--ceiling-z")
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 key)
    list(GET pair 1 flag)
    string(JSON v ERROR_VARIABLE missing GET "${region}" ${key})
    if(NOT missing)
      list(APPEND flags ${flag} ${v})
    endif()
  endforeach()
  set(${var} "${flags}" PARENT_SCOPE)
endfunction()

# Flies <scenario> with `rope_fly --no-render --out <dir>` and fails the test unless it lands home
# with no contact and no exit from the region; with FAIL_OUTSIDE, also where the mapper cleared
# free space outside the region. ROPE_TIME, when set, is GNU time: the flight runs under
# `time -v` and its peak RSS is reported. Reports the route flown, the free space outside the
# region and the real-time factor (flight_time_s / wall_time_s). Leaves metrics in `metrics`.
macro(rope_fly_checked scenario dir)
  set(fly_cmd "${ROPE_FLY}" --world "${scenario}" --no-render --out "${dir}")
  if(ROPE_TIME)
    set(fly_cmd "${ROPE_TIME}" -v ${fly_cmd})
  endif()
  # A failed flight exits non-zero and still writes metrics.json: read it either way.
  execute_process(COMMAND ${fly_cmd} RESULT_VARIABLE fly_rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  file(WRITE "${OUT}/fly.log" "${fly_cmd}\nexit ${fly_rc}\n--- stdout\n${out}\n--- stderr\n${err}")
  set(rss "")
  if(ROPE_TIME AND err MATCHES "Maximum resident set size \\(kbytes\\): ([0-9]+)")
    math(EXPR rss "${CMAKE_MATCH_1} / 1024")
    set(rss ", peak RSS ${rss} MB")
    string(REGEX REPLACE "\n?[ \t]*Command being timed:.*$" "" err "${err}")
  endif()
  string(STRIP "${err}" err)
  if(NOT EXISTS "${dir}/metrics.json")
    message(FATAL_ERROR "${tag}: FAIL at fly (exit ${fly_rc}, no metrics.json): ${err}")
  endif()
  file(READ "${dir}/metrics.json" metrics)
  string(JSON success GET "${metrics}" success)
  string(JSON contacts GET "${metrics}" collisions)
  string(JSON left GET "${metrics}" left_region)
  string(JSON failure ERROR_VARIABLE no_failure GET "${metrics}" failure)
  string(JSON cost ERROR_VARIABLE no_cost GET "${metrics}" path_cost_m)
  string(JSON flown ERROR_VARIABLE no_flown GET "${metrics}" flown_length_m)
  string(JSON outside ERROR_VARIABLE no_outside GET "${metrics}" map free_outside_region_m3)
  string(JSON wall ERROR_VARIABLE no_wall GET "${metrics}" wall_time_s)
  string(JSON flight ERROR_VARIABLE no_flight GET "${metrics}" flight_time_s)
  string(JSON rtf ERROR_VARIABLE no_rtf GET "${metrics}" real_time_factor)
  message(STATUS "${tag}: success ${success}, contacts ${contacts}, left_region ${left}, "
                 "path_cost_m ${cost}, flown_length_m ${flown}, free space mapped outside the "
                 "region ${outside} m^3")
  message(STATUS "${tag}: flight_time_s ${flight}, wall_time_s ${wall}, ${rtf}x real time${rss}")
  if(NOT fly_rc EQUAL 0 OR NOT success OR NOT contacts EQUAL 0 OR NOT left EQUAL 0)
    message(FATAL_ERROR "${tag}: FAIL at fly (exit ${fly_rc}): success ${success}, contacts "
                        "${contacts}, left_region ${left}, failure '${failure}': ${err}")
  endif()
  # As tests/shared_mesh.cmake: the mapper clears no free space outside the region.
  if(FAIL_OUTSIDE AND NOT no_outside AND NOT outside EQUAL 0)
    message(FATAL_ERROR "${tag}: FAIL at fly: ${outside} m^3 of free space mapped outside the region")
  endif()
endmacro()

# The shared public mesh <name> (its path under meshes/) into MESH. SHARED_DIR is the folder that
# holds meshes/; the environment variable ROPE_SHARED_DIR, when set, wins. Without
# SHARED_DIR/meshes, prints "skipped: ../shared/meshes not present" (the tests'
# SKIP_REGULAR_EXPRESSION) and returns from the calling script.
macro(rope_shared_mesh_or_skip name)
  if(NOT "$ENV{ROPE_SHARED_DIR}" STREQUAL "")
    set(SHARED_DIR "$ENV{ROPE_SHARED_DIR}")
  endif()
  get_filename_component(SHARED_DIR "${SHARED_DIR}" ABSOLUTE)
  if(NOT IS_DIRECTORY "${SHARED_DIR}/meshes")
    message("skipped: ../shared/meshes not present")
    message("  (no ${SHARED_DIR}/meshes: ROPE_SHARED_DIR, in the CMake cache or the environment, "
            "names the folder that holds meshes/${name})")
    return()
  endif()
  set(MESH "${SHARED_DIR}/meshes/${name}")
  if(NOT EXISTS "${MESH}" OR IS_DIRECTORY "${MESH}")
    message(FATAL_ERROR "${SHARED_DIR}/meshes is there but holds no ${name}")
  endif()
endmacro()
