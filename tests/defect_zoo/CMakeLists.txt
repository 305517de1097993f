# The defect zoo flown end to end (defect_zoo.cmake): each kind of mesh defect made from a
# generated world by `rope_world defect`, inspected, proposed with the options and region of its
# sidecar, checked and flown. Label `zoo`. Out of the default run: without ROPE_DEFECT_ZOO=1 in
# the environment each test reports itself skipped; run them with
#   ROPE_DEFECT_ZOO=1 ctest --test-dir build -L zoo --output-on-failure
# defect_zoo_<env>_<kind>: inspect's options, the sidecar's where inspect misses one.
# defect_zoo_inspect_only_<env>_<kind>: inspect's options alone, for the kinds inspect cannot see
# (an untagged up axis on a mine that is not flat, an untagged unit).
set(ROPE_DEFECT_ZOO_VARIANTS
  sidecar:env2:roofless sidecar:env2:open-ends sidecar:env2:floor-hole sidecar:env2:inside-out
  sidecar:env2:y-up sidecar:env2:centimetres sidecar:env2:centimetres-dae
  sidecar:env2:stray-parts sidecar:env2:dup-names sidecar:env2:quads
  sidecar:env1:roofless sidecar:env1:open-ends sidecar:env1:floor-hole
  sidecar:env3:roofless sidecar:env3:floor-hole
  sidecar:stope-depth-60:roofless sidecar:stope-depth-60:open-ends
  inspect:env2:y-up inspect:env2:centimetres)
foreach(variant IN LISTS ROPE_DEFECT_ZOO_VARIANTS)
  string(REPLACE ":" ";" parts "${variant}")
  list(GET parts 0 options)
  list(GET parts 1 env)
  list(GET parts 2 kind)
  if(options STREQUAL "inspect")
    set(test defect_zoo_inspect_only_${env}_${kind})
  else()
    set(test defect_zoo_${env}_${kind})
  endif()
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DROPE_WORLD=$<TARGET_FILE:rope_world>
      -DROPE_MESH=$<TARGET_FILE:rope_mesh> -DROPE_SCENARIO=$<TARGET_FILE:rope_scenario>
      -DROPE_FLY=$<TARGET_FILE:rope_fly> -DENV=${env} -DKIND=${kind} -DSEED=1
      -DOPTIONS=${options} -DOUT=${PROJECT_BINARY_DIR}/test_output/defect_zoo/${test}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/defect_zoo.cmake)
  set_tests_properties(${test} PROPERTIES TIMEOUT 900 LABELS zoo
    SKIP_REGULAR_EXPRESSION "skipped: set ROPE_DEFECT_ZOO=1")
endforeach()
