cmake_minimum_required(VERSION 3.25)
project(rbpf-slam VERSION 0.1.0 LANGUAGES CXX)

# Real-time 2D laser SLAM: a Rao-Blackwellized particle filter after
# Grisetti, Stachniss, Burgard (2007), parallel over particles with OpenMP.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RBPF_OPENMP "Run particle-independent steps in parallel with OpenMP" ON)
option(RBPF_BUILD_TESTS "Build the test suite" ON)
option(RBPF_SIMD "SSE2 / aarch64 NEON in the scan matcher's beam search (OFF: scalar; same results)" ON)
option(RBPF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang: -fsanitize=fuzzer,address,undefined)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json 3 REQUIRED)
if(RBPF_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# A compiler cache when there is one: a fresh clone on the same machine
# reuses the objects of earlier builds (paths are hashed relative to the
# clone, so a clone elsewhere hits too).
find_program(RBPF_CCACHE ccache)
if(RBPF_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${RBPF_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction: GCC fuses a*b+c on FMA targets (aarch64)
# by default, even with -std=c++17, which changes the last bit. Off, every
# build (x86, armhf, aarch64, SIMD or scalar) rounds the same way.
add_compile_options(-ffp-contract=off)
# The compile options of the code with `omp` pragmas (rbpf_core, and the test
# of parallel_for.h): OpenMP's, or none and no warning for the pragmas the
# serial build ignores. Only there: everything else compiles the same in the
# OpenMP and the serial build, so the compiler cache serves one from the other.
if(RBPF_OPENMP)
  separate_arguments(RBPF_OPENMP_COMPILE_OPTIONS UNIX_COMMAND "${OpenMP_CXX_FLAGS}")
else()
  set(RBPF_OPENMP_COMPILE_OPTIONS -Wno-unknown-pragmas)
endif()

# Header-only vocabulary shared by every layer: poses, scans, map images.
add_library(rbpf_types INTERFACE)
target_include_directories(rbpf_types INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rbpf_types INTERFACE Eigen3::Eigen)

add_subdirectory(src/core)
add_subdirectory(src/io)
add_subdirectory(src/sim)
add_subdirectory(src/lcm)
add_subdirectory(src/app)
add_subdirectory(tools)

if(RBPF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # rbpf_add_test(NAME SOURCES... LIBS ... LABELS ... [COST N]): a gtest executable, one
  # per test folder (and one per unit that replaces the global operator new:
  # tests/core/failing_new.h). The tests find the source tree through the
  # environment variable RBPF_SOURCE_DIR, not a compile definition: an
  # absolute path in the compile command would keep the compiler cache from
  # serving another clone. Tests are listed when ctest first runs them
  # (PRE_TEST), not at build time, where a cross build would start every
  # test binary under its emulator. COST: ctest starts tests of a higher cost
  # first, so that on a fresh build directory (no timings yet) the long ones
  # do not come last and leave the other cores idle.
  function(rbpf_add_test name)
    cmake_parse_arguments(T "" "COST" "SOURCES;LIBS;LABELS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
    set(properties ENVIRONMENT "RBPF_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    if(T_LABELS)
      list(APPEND properties LABELS "${T_LABELS}")
    endif()
    if(T_COST)
      list(APPEND properties COST ${T_COST})
    endif()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endfunction()
  add_subdirectory(tests/core)
  add_subdirectory(tests/io)
  add_subdirectory(tests/sim)
  add_subdirectory(tests/e2e)
  add_subdirectory(tests/app)
  add_subdirectory(tests/lcm)
endif()
# Fuzz targets: libFuzzer binaries with RBPF_FUZZ, replay tests with RBPF_BUILD_TESTS.
if(RBPF_BUILD_TESTS OR RBPF_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(cmake/packaging.cmake)
