find_package(GTest REQUIRED)
include(GoogleTest)

# rope_add_test(<name> SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s] [CONCURRENCY case...])
# A gtest binary whose cases are registered with ctest one by one.
# Without LABELS, a module's tests (<module>/test) are labelled `unit` and the cross-module
# regressions of tests/ `scenario` (scripts/sanitize.sh --unit runs `ctest -L '^unit$'`).
# CONCURRENCY names the cases (gtest names, `*` a wildcard) that run rope's code on several
# threads at once: they are labelled `concurrency` too, and the target rope_concurrency_tests
# builds their binary (scripts/sanitize.sh --thread runs them under ThreadSanitizer).
# Tests run in <build>/test_output/<name> so that they write only under the build tree.
function(rope_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS;CONCURRENCY" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  rope_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    ROPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ROPE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT ARG_LABELS)
    if(CMAKE_CURRENT_SOURCE_DIR STREQUAL "${PROJECT_SOURCE_DIR}/tests")
      set(ARG_LABELS scenario)
    else()
      set(ARG_LABELS unit)
    endif()
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if("unit" IN_LIST ARG_LABELS)
    # The target rope_unit_tests builds these and what they run (scripts/sanitize.sh --unit).
    set_property(GLOBAL APPEND PROPERTY ROPE_UNIT_TEST_TARGETS ${name})
  endif()
  set(workdir ${PROJECT_BINARY_DIR}/test_output/${name})
  file(MAKE_DIRECTORY ${workdir})
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${workdir}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}")
  if(ARG_CONCURRENCY)
    set_property(GLOBAL APPEND PROPERTY ROPE_CONCURRENCY_TEST_TARGETS ${name})
    # The cases are known only once ctest has listed the binary (DISCOVERY_MODE PRE_TEST): this
    # file, included by ctest after the discovered one, relabels those that match.
    set(patterns "")
    foreach(case IN LISTS ARG_CONCURRENCY)
      string(REPLACE "." "[.]" case "${case}")  # gtest names: letters, digits, _ . /
      string(REPLACE "*" ".*" case "${case}")
      list(APPEND patterns "${case}")
    endforeach()
    list(JOIN patterns "|" regex)
    set(relabel ${CMAKE_CURRENT_BINARY_DIR}/${name}_concurrency.cmake)
    file(WRITE ${relabel}
      "foreach(t IN LISTS ${name}_TESTS)\n"
      "  if(t MATCHES [==[^(${regex})$]==])\n"
      "    set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABELS};concurrency\")\n"
      "  endif()\n"
      "endforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${relabel})
  endif()
endfunction()
