# Odroid X2 (Samsung Exynos 4412: 4 x Cortex-A9 with NEON, VFPv3), Debian armhf:
#   cmake --preset armhf      (after tools/ci/sysroot.sh armhf; see docs/BOARDS.md)
# The hard-float ABI is Debian armhf's; NEON is the Odroid's (Debian's armhf
# baseline is VFPv3-D16 without NEON, so this build needs a NEON board).
# Override with -DRBPF_TARGET_CPU=cortex-a7 (or -a15) for other boards.
set(CMAKE_SYSTEM_PROCESSOR arm)
set(RBPF_TRIPLET arm-linux-gnueabihf)
set(RBPF_DEB_ARCH armhf)
set(RBPF_QEMU qemu-arm)
set(RBPF_TARGET_CPU cortex-a9 CACHE STRING "-mcpu of the target")
set(RBPF_QEMU_CPU cortex-a9 CACHE STRING "qemu-arm -cpu that runs the tests")
# -Wno-psabi: GCC notes that std::vector iterators are passed differently
# since GCC 7.1 at every use; it matters only when linking objects from GCC < 7.
set(RBPF_ARCH_FLAGS "-mcpu=${RBPF_TARGET_CPU} -mfpu=neon -mfloat-abi=hard -Wno-psabi")
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
