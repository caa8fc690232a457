# Asus Eee PC 1015 (Intel Atom N550: 2 cores / 4 hyper-threads, Bonnell core),
# 64-bit Debian amd64:   cmake --preset atom
#
# The N550 is x86-64 capable (Intel 64), so this targets amd64 with the host
# g++ and the host's amd64 libraries (zlib, libgomp): -m64 -march=bonnell
# -mtune=bonnell, i.e. SSE3/SSSE3 and MOVBE, no SSE4 or AVX. A 32-bit (i386)
# build would only make sense for a 32-bit OS image; see docs/BOARDS.md.
#
# Bonnell's instructions are a subset of a modern x86-64 CPU's, except MOVBE,
# which some hosts lack. RBPF_QEMU_CPU chooses how the tests run:
#   auto (default)  natively if this host has SSSE3 and MOVBE, else under
#                   qemu-x86_64 -cpu Conroe,+movbe (Core 2's ISA plus MOVBE:
#                   Bonnell's instruction set). qemu-user runs newer
#                   instructions too, so neither way proves the binary is
#                   Bonnell-only; tools/ci/cross-test.sh atom checks that by
#                   disassembly.
#   none            always natively
#   <qemu model>    always under qemu-x86_64 -cpu <model>, e.g. Conroe,+movbe
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(CMAKE_C_COMPILER gcc)
set(CMAKE_CXX_COMPILER g++)
set(RBPF_TARGET_CPU bonnell CACHE STRING "-march/-mtune of the target")
set(RBPF_QEMU_CPU auto CACHE STRING "auto, none, or a qemu-x86_64 -cpu model that runs the tests")
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES RBPF_TARGET_CPU RBPF_QEMU_CPU)
set(CMAKE_C_FLAGS_INIT "-m64 -march=${RBPF_TARGET_CPU} -mtune=${RBPF_TARGET_CPU}")
set(CMAKE_CXX_FLAGS_INIT "${CMAKE_C_FLAGS_INIT}")
set(GTest_DIR "${CMAKE_CURRENT_LIST_DIR}/gtest" CACHE PATH "GoogleTest built from source for the target")

set(_rbpf_qemu_cpu "${RBPF_QEMU_CPU}")
if(_rbpf_qemu_cpu STREQUAL "auto")
  set(_rbpf_qemu_cpu "Conroe,+movbe")
  if(EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo _rbpf_flags REGEX "^flags" LIMIT_COUNT 1)
    if(_rbpf_flags MATCHES " movbe" AND _rbpf_flags MATCHES " ssse3")
      set(_rbpf_qemu_cpu none)
    endif()
  endif()
endif()
if(NOT _rbpf_qemu_cpu STREQUAL "none")
  set(CMAKE_CROSSCOMPILING_EMULATOR qemu-x86_64 -cpu ${_rbpf_qemu_cpu})
endif()
