# Installs the build BUILD into a fresh PREFIX (what a consumer would find with find_package).
# Usage: cmake -DPREFIX=... -DBUILD=... [-DCONFIG=...] -P cmake_install_fresh.cmake
foreach(v PREFIX BUILD)
  if(NOT ${v})
    message(FATAL_ERROR "cmake_install_fresh.cmake: -D${v}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE ${PREFIX})
set(config_args)
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${PREFIX} ${config_args}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD} --prefix ${PREFIX} failed (${rc})")
endif()
foreach(f lib/cmake/rope/rope-config.cmake lib/cmake/rope/rope-config-version.cmake
    include/rope/planner/planner.h)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "cmake --install did not write ${PREFIX}/${f}")
  endif()
endforeach()
