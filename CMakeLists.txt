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
