# Raspberry Pi 3 (4 x Cortex-A53) and 4 (4 x Cortex-A72), 64-bit Debian arm64:
#   cmake --preset aarch64    (after tools/ci/sysroot.sh arm64; see docs/BOARDS.md)
# cortex-a53 code runs on both boards; -DRBPF_TARGET_CPU=cortex-a72 tunes for
# the Pi 4 only.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(RBPF_TRIPLET aarch64-linux-gnu)
set(RBPF_DEB_ARCH arm64)
set(RBPF_QEMU qemu-aarch64)
set(RBPF_TARGET_CPU cortex-a53 CACHE STRING "-mcpu of the target")
set(RBPF_QEMU_CPU cortex-a53 CACHE STRING "qemu-aarch64 -cpu that runs the tests")
set(RBPF_ARCH_FLAGS "-mcpu=${RBPF_TARGET_CPU}")
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
