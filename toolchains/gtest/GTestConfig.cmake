# find_package(GTest) for the toolchains in toolchains/: the distribution's
# libgtest is built for the host, so compile GoogleTest from its source
# (Debian's googletest package, /usr/src/googletest) for the target, as part
# of this build. The top CMakeLists needs no change: CMake's FindGTest asks
# for this config package first, and the toolchain sets GTest_DIR to here.
set(RBPF_GTEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest sources built for the target")
if(NOT TARGET gtest)
  if(NOT EXISTS "${RBPF_GTEST_SOURCE_DIR}/CMakeLists.txt")
    message(FATAL_ERROR "no GoogleTest sources at ${RBPF_GTEST_SOURCE_DIR} "
                        "(apt-get install googletest, or set RBPF_GTEST_SOURCE_DIR)")
  endif()
  # Only the gtest libraries, never installed into the package.
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory("${RBPF_GTEST_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL)
endif()
# googletest's own CMakeLists defines GTest::gtest and GTest::gtest_main.
set(GTest_FOUND TRUE)
