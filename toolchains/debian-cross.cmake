# Shared part of the Debian cross toolchains (armhf, arm64). The including file
# sets RBPF_TRIPLET (arm-linux-gnueabihf), RBPF_DEB_ARCH (armhf), RBPF_QEMU
# (qemu-arm), RBPF_ARCH_FLAGS and the cache defaults RBPF_TARGET_CPU and
# RBPF_QEMU_CPU. Needs: apt-get install g++-<triplet> qemu-user, and the
# sysroot from `tools/ci/sysroot.sh <deb-arch>` (tools/ci/cross-test.sh does both).
#
# Where each part of the target comes from:
#   C/C++ runtime, libgomp   the cross compiler's own /usr/<triplet> (Debian's
#                            *-cross packages), so no CMAKE_SYSROOT is set: the
#                            compiler already knows its libc.
#   zlib, LCM, glib          RBPF_SYSROOT, the target's .debs unpacked by
#                            tools/ci/sysroot.sh (never dpkg-installed: a second
#                            libc under multiarch on the host is asking for it).
#   Eigen, CLI11, nlohmann   the host's header-only packages; they hold no
#                            target code. Their config directories are named
#                            below because the find root path excludes "/".
#   GoogleTest               built from the host's /usr/src/googletest for the
#                            target (toolchains/gtest/GTestConfig.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${RBPF_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${RBPF_TRIPLET}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${RBPF_TRIPLET})
set(CMAKE_C_FLAGS_INIT "${RBPF_ARCH_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RBPF_ARCH_FLAGS}")

# CMAKE_CURRENT_LIST_DIR, not CMAKE_SOURCE_DIR: try_compile projects read this
# file too, from their own source directory.
get_filename_component(_rbpf_source_dir "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
set(RBPF_SYSROOT "${_rbpf_source_dir}/build-sysroot/${RBPF_DEB_ARCH}"
    CACHE PATH "Target libraries unpacked by tools/ci/sysroot.sh ${RBPF_DEB_ARCH}")
if(NOT EXISTS "${RBPF_SYSROOT}/usr/include/zlib.h")
  message(FATAL_ERROR "no target sysroot at ${RBPF_SYSROOT}: run tools/ci/sysroot.sh ${RBPF_DEB_ARCH} "
                      "(or set RBPF_SYSROOT)")
endif()
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES RBPF_SYSROOT RBPF_TARGET_CPU RBPF_QEMU_CPU)
# liblcm.so needs libglib-2.0 (and glib its own): the linker finds them here.
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "-Wl,-rpath-link,${RBPF_SYSROOT}/lib/${RBPF_TRIPLET}:${RBPF_SYSROOT}/usr/lib/${RBPF_TRIPLET}")

# Libraries, headers and packages from the target only; programs from the host.
set(CMAKE_FIND_ROOT_PATH "${RBPF_SYSROOT}" /usr/${RBPF_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3Config.cmake (header-only, from the host)")
set(CLI11_DIR /usr/share/cmake/CLI11 CACHE PATH "CLI11Config.cmake (header-only, from the host)")
set(nlohmann_json_DIR /usr/share/cmake/nlohmann_json CACHE PATH
    "nlohmann_jsonConfig.cmake (header-only, from the host)")
set(GTest_DIR "${CMAKE_CURRENT_LIST_DIR}/gtest" CACHE PATH "GoogleTest built from source for the target")

# ctest, gtest_discover_tests and try_run run target programs through qemu-user:
# -L makes the cross libc's ld.so and libraries the guest's /lib, and the
# guest's LD_LIBRARY_PATH (-E, so the host qemu itself is untouched) adds
# libstdc++/libgomp of the cross compiler and the sysroot's zlib.
set(CMAKE_CROSSCOMPILING_EMULATOR
    ${RBPF_QEMU} -L /usr/${RBPF_TRIPLET} -cpu ${RBPF_QEMU_CPU}
    -E LD_LIBRARY_PATH=/usr/${RBPF_TRIPLET}/lib:${RBPF_SYSROOT}/lib/${RBPF_TRIPLET}:${RBPF_SYSROOT}/usr/lib/${RBPF_TRIPLET})
