# Rebuilds one world's map with rope_map and compares it byte for byte with the committed one.
# -DROPE_MAP=<binary> -DWORLD=<scenario yaml> -DOUT=<dir> -DEXPECTED=<committed map.bt>
execute_process(COMMAND ${ROPE_MAP} --world ${WORLD} --out ${OUT}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rope_map failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/map.bt ${EXPECTED}
                RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "${OUT}/map.bt differs from ${EXPECTED}: the lidar or mapper changed; "
                      "rebuild worlds/maps and the best-known costs (worlds/best_known/README.md)")
endif()
