# Sanitizer and fuzzer builds, applied per target by rope_target_defaults() (no global flags).
#
#   -DROPE_SANITIZE=ON   AddressSanitizer (with LeakSanitizer) + UndefinedBehaviorSanitizer,
#                        float-cast-overflow included, every report fatal (-fno-sanitize-recover),
#                        on every rope library, binary and test. g++ 12 or clang 14.
#                        Executables get the suppression files of tests/sanitizers/ compiled in
#                        as their default options, so `ctest` in that build needs no environment.
#   -DROPE_SANITIZE=thread
#                        ThreadSanitizer on every rope target, every report fatal (halt_on_error,
#                        compiled in as above with tests/sanitizers/tsan.supp). oneTBB is replaced
#                        by tests/sanitizers/tsan_tbb (the same API on plain std::threads): Debian's
#                        libtbb is not instrumented, and TSan would report every task its scheduler
#                        hands to a worker. clang 14 (scripts/sanitize.sh --thread) or g++ 12.
#   -DROPE_FUZZ=ON       libFuzzer harnesses in fuzz/ (clang only: -DCMAKE_CXX_COMPILER=clang++-14).
#                        Implies ROPE_SANITIZE; rope's libraries get -fsanitize=fuzzer-no-link for
#                        coverage, the harnesses link -fsanitize=fuzzer. Build only the fuzz targets
#                        (`cmake --build B --target rope_fuzzers`): they need rope::sim and
#                        rope::planner, not PCL, VTK or the renderer.
set(ROPE_SANITIZE OFF CACHE STRING
  "Sanitizers on every rope target: OFF, ON (ASan + UBSan, fatal reports) or thread (TSan)")
set_property(CACHE ROPE_SANITIZE PROPERTY STRINGS OFF ON thread)
option(ROPE_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang; implies ROPE_SANITIZE)" OFF)

# ROPE_TSAN: the ThreadSanitizer build (ROPE_SANITIZE=thread); ROPE_SANITIZE alone is true in both.
set(ROPE_TSAN OFF)
if(ROPE_SANITIZE STREQUAL "thread")
  set(ROPE_TSAN ON)
endif()

if(ROPE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROPE_FUZZ needs clang (libFuzzer): configure a separate build dir with "
      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(ROPE_TSAN)
    message(FATAL_ERROR "ROPE_FUZZ runs under ASan + UBSan, not with ROPE_SANITIZE=thread")
  endif()
  set(ROPE_SANITIZE ON CACHE STRING "" FORCE)
endif()

set(ROPE_SANITIZER_DIR ${PROJECT_SOURCE_DIR}/tests/sanitizers)

if(ROPE_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$")
    message(FATAL_ERROR "ROPE_SANITIZE needs g++ or clang, not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(ROPE_TSAN)
    set(ROPE_SANITIZER_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
    set(rope_sanitizer_options tsan_options.cc.in)
  else()
    # float-cast-overflow is not part of g++'s -fsanitize=undefined: name it (g++ >= 5, clang).
    set(ROPE_SANITIZER_FLAGS
      -fsanitize=address,undefined,float-cast-overflow
      -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
    set(rope_sanitizer_options sanitizer_options.cc.in)
  endif()
  # Line tables only: file:line in every report at a fraction of -g's build time. The optimisation
  # level overrides the build type's (target options come after CMAKE_CXX_FLAGS_<CONFIG>): -O1,
  # ASan's own advice, compiles in half the time of Release's -O3 (apps/worlds/rope_mesh.cc, CPU
  # seconds: g++ 12 44 s at -O3 and 22 s at -O1, clang 14 17 s at -O1).
  set(ROPE_SANITIZE_OPTIMIZE "-O1" CACHE STRING
    "Optimisation flag of the sanitizer and fuzzer builds (overrides the build type's)")
  set(ROPE_SANITIZER_COMPILE_FLAGS -g1 ${ROPE_SANITIZE_OPTIMIZE})
  # Default runtime options of every sanitized executable (the sanitizers call these functions at
  # start-up; the environment's ASAN_OPTIONS etc. still override them).
  configure_file(${ROPE_SANITIZER_DIR}/${rope_sanitizer_options}
    ${PROJECT_BINARY_DIR}/generated/rope_sanitizer_options.cc @ONLY)
  add_library(rope_sanitizer_options OBJECT
    ${PROJECT_BINARY_DIR}/generated/rope_sanitizer_options.cc)
  target_compile_options(rope_sanitizer_options PRIVATE ${ROPE_SANITIZER_FLAGS})
  message(STATUS "rope: sanitizers on (${CMAKE_CXX_COMPILER_ID}): ${ROPE_SANITIZER_FLAGS}")
endif()

# rope_target_sanitize(<target>): the sanitizer flags on one target, and on an executable the
# compiled-in default options. Called by rope_target_defaults(); a no-op without ROPE_SANITIZE.
function(rope_target_sanitize target)
  if(NOT ROPE_SANITIZE)
    return()
  endif()
  set(flags ${ROPE_SANITIZER_FLAGS} ${ROPE_SANITIZER_COMPILE_FLAGS})
  if(ROPE_FUZZ)
    list(APPEND flags -fsanitize=fuzzer-no-link)
  endif()
  target_compile_options(${target} PRIVATE ${flags})
  if(ROPE_TSAN)
    # <tbb/...> is tests/sanitizers/tsan_tbb's, ahead of the system's oneTBB.
    target_include_directories(${target} BEFORE PRIVATE ${ROPE_SANITIZER_DIR}/tsan_tbb)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE" OR type STREQUAL "SHARED_LIBRARY" OR type STREQUAL "MODULE_LIBRARY")
    target_link_options(${target} PRIVATE ${ROPE_SANITIZER_FLAGS})
  else()
    # A static library passes the runtime on to whatever links it.
    target_link_options(${target} INTERFACE ${ROPE_SANITIZER_FLAGS})
  endif()
  if(type STREQUAL "EXECUTABLE")
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:rope_sanitizer_options>)
  endif()
endfunction()
