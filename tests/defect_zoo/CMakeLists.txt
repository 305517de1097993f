# The defect zoo flown end to end (defect_zoo.cmake): each kind of mesh defect made from a
# generated world by `rope_world defect`, inspected, proposed with the options and region of its
# sidecar, checked and flown. Label `zoo`. Out of the default run: without ROPE_DEFECT_ZOO=1 in
# the environment each test reports itself skipped; run them with
#   ROPE_DEFECT_ZOO=1 ctest --test-dir build -L zoo --output-on-failure
set(ROPE_DEFECT_ZOO_VARIANTS
  env2:roofless env2:open-ends env2:floor-hole env2:inside-out env2:y-up env2:centimetres
  env2:centimetres-dae env2:stray-parts env2:dup-names env2:quads
  env1:roofless env1:open-ends env1:floor-hole)
foreach(variant IN LISTS ROPE_DEFECT_ZOO_VARIANTS)
  string(REPLACE ":" ";" parts "${variant}")
  list(GET parts 0 env)
  list(GET parts 1 kind)
  add_test(NAME defect_zoo_${env}_${kind}
    COMMAND ${CMAKE_COMMAND} -DROPE_WORLD=$<TARGET_FILE:rope_world>
      -DROPE_MESH=$<TARGET_FILE:rope_mesh> -DROPE_SCENARIO=$<TARGET_FILE:rope_scenario>
      -DROPE_FLY=$<TARGET_FILE:rope_fly> -DENV=${env} -DKIND=${kind} -DSEED=1
      -DOUT=${PROJECT_BINARY_DIR}/test_output/defect_zoo/${env}-${kind}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/defect_zoo.cmake)
  set_tests_properties(defect_zoo_${env}_${kind} PROPERTIES TIMEOUT 900 LABELS zoo
    SKIP_REGULAR_EXPRESSION "skipped: set ROPE_DEFECT_ZOO=1")
endforeach()
