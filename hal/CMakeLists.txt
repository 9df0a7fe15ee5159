# Hardware interfaces: plain types and the component lifecycle.
add_library(seactl_hal
  src/hardware_component.cpp
  src/hardware_backend.cpp
  src/log_taper.cpp
)
target_include_directories(seactl_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(seactl_hal PRIVATE seactl_warnings)

# The simulated-plant backend of both rigs.
add_library(seactl_hal_sim
  sim/src/sim_drive.cpp
  sim/src/srpar_plant.cpp
  sim/src/epos_drive_model.cpp
  sim/src/srpar_rig_plant.cpp
  sim/src/srpar_sim_backend.cpp
  sim/src/rotary_joint_plant.cpp
  sim/src/rotary_sim_backend.cpp
)
target_include_directories(seactl_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim/include)
target_link_libraries(seactl_hal_sim PUBLIC seactl_hal seactl_core PRIVATE seactl_warnings)

# Every backend by name: the one place that knows them all, above the core and the HAL seam.
add_library(seactl_backends backends/src/backends.cpp)
target_include_directories(seactl_backends PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/backends/include)
target_link_libraries(seactl_backends PUBLIC seactl_run seactl_hal_sim PRIVATE seactl_warnings)
