cmake_minimum_required(VERSION 3.25)
project(seactl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(SEACTL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SEACTL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEACTL_SANITIZE "Build with ASan + UBSan (vptr off: it crashes LCM 1.3.1 callbacks)" OFF)

# Dependencies, found the ordinary way.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
if(SEACTL_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SEACTL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Project code is warning-free; warnings are errors.
add_library(seactl_warnings INTERFACE)
target_compile_options(seactl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)

if(SEACTL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# The controller core: models, configuration, and (later) the control laws.
add_subdirectory(src)
# Hardware interfaces and their backends (simulated plant now; SocketCAN/EPOS later).
add_subdirectory(hal)
# Thin programs.
add_subdirectory(apps)

if(SEACTL_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(test)
endif()

# The install a rig PC uses (docs/rig-pc.md): `cmake --install build/release` (prefix /usr for
# the package's layout), or the Debian package `cpack -G DEB` (in build/release) with the same
# files and its dependencies named.
#   bin/seactl                            the program
#   share/seactl/config                   the shipped configuration (the commands' defaults)
#   share/seactl/tools/telemetry          decode, plot, CSV, live view (python3)
#   share/seactl/tools/identify           the plot of `seactl identify --out` (python3)
#   share/seactl/python/seactl_lcm        the telemetry's LCM types for them
#   lib/systemd/system/seactl.service     the unit; /etc/default/seactl names its run file
#   share/doc/seactl                      README and docs/
include(GNUInstallDirs)
install(TARGETS seactl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/seactl/config
  PATTERN build EXCLUDE PATTERN "*.lcmlog" EXCLUDE)
file(GLOB seactl_telemetry_tools ${PROJECT_SOURCE_DIR}/tools/telemetry/*.py)
install(PROGRAMS ${seactl_telemetry_tools} DESTINATION ${CMAKE_INSTALL_DATADIR}/seactl/tools/telemetry)
install(PROGRAMS tools/identify/plot_identification.py
  DESTINATION ${CMAKE_INSTALL_DATADIR}/seactl/tools/identify)
install(DIRECTORY ${SEACTL_LCM_PYTHON_DIR}/seactl_lcm DESTINATION ${CMAKE_INSTALL_DATADIR}/seactl/python)
install(FILES tools/seactl.service DESTINATION lib/systemd/system)
# /etc/default, outside the prefix as Debian has it (with DESTDIR for a staged install).
install(FILES tools/seactl.default DESTINATION /etc/default RENAME seactl)
file(GLOB seactl_docs ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES README.md ${seactl_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME seactl)
set(CPACK_PACKAGE_VENDOR "seactl")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Real-time controller for series-elastic-actuator robots")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "seactl maintainers <seactl@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The shared libraries seactl links (yaml-cpp, urdfdom, LCM, glib, ...), found by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# The tools: python3 alone decodes and exports; the plots and the live view need matplotlib.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA "${PROJECT_SOURCE_DIR}/tools/debian/postinst"
  "${PROJECT_SOURCE_DIR}/tools/debian/conffiles")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)
include(CPack)
