# Installation and the Debian package, for the host or any toolchain in
# toolchains/:   cmake --build --preset armhf && (cd build-armhf && cpack)
# gives build-armhf/rbpf-slam_<version>_armhf.deb. Layout under the prefix:
#   bin/rbpf-slam
#   share/rbpf-slam/board/*.json    found by `rbpf-slam map --board NAME`
#                                   through <exe>/../share/rbpf-slam/board
#   share/doc/rbpf-slam/            README.md, docs/BOARDS.md
#   lib/systemd/system/rbpf-slam.service   `live` as a service (board/service/)
#   /etc/rbpf-slam/live.conf, params.json  its settings (conffiles: an upgrade
#                                          keeps the user's)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/board/ DESTINATION share/rbpf-slam/board
        FILES_MATCHING PATTERN "*.json" PATTERN "service" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/board/service/rbpf-slam.service DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/board/service/live.conf ${PROJECT_SOURCE_DIR}/board/service/params.json
        DESTINATION /etc/rbpf-slam)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/deb-control/conffiles
     "/etc/rbpf-slam/live.conf\n/etc/rbpf-slam/params.json\n")
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/BOARDS.md
        DESTINATION share/doc/rbpf-slam)

# The Debian architecture: the toolchain's (RBPF_DEB_ARCH), else from the
# target processor, else whatever dpkg says the host is (CPack's default).
if(NOT DEFINED RBPF_DEB_ARCH)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
    set(RBPF_DEB_ARCH amd64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(RBPF_DEB_ARCH arm64)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
    set(RBPF_DEB_ARCH armhf)
  endif()
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rbpf-slam)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "2D laser SLAM with a Rao-Blackwellized particle filter, for small boards")
set(CPACK_PACKAGE_CONTACT "rbpf-slam maintainers <rbpf-slam@localhost>"
    CACHE STRING "Maintainer field of the .deb")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)  # with the toolchain's strip (CMAKE_STRIP)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # rbpf-slam_0.1.0_armhf.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
if(RBPF_DEB_ARCH)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${RBPF_DEB_ARCH})
endif()
# Written out rather than by dpkg-shlibdeps, which needs the target's libraries
# registered with dpkg (they are not: see tools/ci/sysroot.sh). The versions are
# Debian 12's, the release the cross compilers and the sysroot come from; the
# binary needs GLIBC_2.35 and GLIBCXX_3.4.29 symbols at most.
set(_rbpf_depends "libc6 (>= 2.35), libgcc-s1, libstdc++6 (>= 11), zlib1g (>= 1:1.2.3.4), liblcm1 (>= 1.3.1)")
if(RBPF_OPENMP)
  string(APPEND _rbpf_depends ", libgomp1")
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${_rbpf_depends}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_CURRENT_BINARY_DIR}/deb-control/conffiles)
include(CPack)
