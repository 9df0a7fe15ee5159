# Telemetry over LCM (owned by the telemetry work; see include/seactl/telemetry).
#
# Targets:
#   seactl_lcm_gen    custom target: runs lcm-gen (C++ and Python) on lcm/*.lcm at build time
#   seactl_lcm_types  INTERFACE: the generated C++ headers (SYSTEM include dir), depends on the above
#   seactl_telemetry  the telemetry library (LCM publisher, rings, telemetry thread); it neither
#                     needs nor is needed by seactl_core
# Variables (CACHE INTERNAL, i.e. global) and the same-named GLOBAL properties:
#   SEACTL_LCM_PYTHON_DIR  the generated Python package root (put it on PYTHONPATH)
#   SEACTL_LCM_CPP_DIR     the generated C++ include root

find_program(SEACTL_LCM_GEN lcm-gen)
if(NOT SEACTL_LCM_GEN)
  message(FATAL_ERROR
    "lcm-gen not found: install the Debian package liblcm-bin (tools/setup.sh does), "
    "or pass -DSEACTL_LCM_GEN=/path/to/lcm-gen")
endif()
find_package(Threads REQUIRED)

set(seactl_lcm_types_names latency_stats_t cycle_sample_t status_t event_t)
set(seactl_lcm_out ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(seactl_lcm_sources "")
set(seactl_lcm_outputs ${seactl_lcm_out}/python/seactl_lcm/__init__.py)
foreach(t IN LISTS seactl_lcm_types_names)
  list(APPEND seactl_lcm_sources ${CMAKE_CURRENT_SOURCE_DIR}/lcm/${t}.lcm)
  list(APPEND seactl_lcm_outputs
    ${seactl_lcm_out}/cpp/seactl_lcm/${t}.hpp
    ${seactl_lcm_out}/python/seactl_lcm/${t}.py)
endforeach()

# Regenerate from scratch each time: lcm-gen --python merges into an existing __init__.py.
add_custom_command(
  OUTPUT ${seactl_lcm_outputs}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${seactl_lcm_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${seactl_lcm_out}/cpp ${seactl_lcm_out}/python
  COMMAND ${SEACTL_LCM_GEN} --cpp --cpp-hpath ${seactl_lcm_out}/cpp ${seactl_lcm_sources}
  COMMAND ${SEACTL_LCM_GEN} --python --ppath ${seactl_lcm_out}/python ${seactl_lcm_sources}
  DEPENDS ${seactl_lcm_sources}
  COMMENT "lcm-gen: seactl_lcm types (C++ and Python)"
  VERBATIM)
add_custom_target(seactl_lcm_gen ALL DEPENDS ${seactl_lcm_outputs})

add_library(seactl_lcm_types INTERFACE)
# SYSTEM: the generated headers are not -Wpedantic clean (void* vs function pointer compare).
target_include_directories(seactl_lcm_types SYSTEM INTERFACE ${seactl_lcm_out}/cpp)
target_link_libraries(seactl_lcm_types INTERFACE PkgConfig::LCM)
add_dependencies(seactl_lcm_types seactl_lcm_gen)

set(SEACTL_LCM_PYTHON_DIR ${seactl_lcm_out}/python CACHE INTERNAL
  "lcm-gen generated Python package root (seactl_lcm)")
set(SEACTL_LCM_CPP_DIR ${seactl_lcm_out}/cpp CACHE INTERNAL
  "lcm-gen generated C++ include root (seactl_lcm)")
set_property(GLOBAL PROPERTY SEACTL_LCM_PYTHON_DIR ${SEACTL_LCM_PYTHON_DIR})
set_property(GLOBAL PROPERTY SEACTL_LCM_CPP_DIR ${SEACTL_LCM_CPP_DIR})

add_library(seactl_telemetry
  lcm_telemetry_publisher.cpp
  telemetry_thread.cpp
)
target_include_directories(seactl_telemetry PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seactl_telemetry
  PUBLIC PkgConfig::LCM seactl_lcm_types Threads::Threads
  PRIVATE seactl_warnings)
