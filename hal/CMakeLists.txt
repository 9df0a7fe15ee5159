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
target_link_libraries(seactl_backends PUBLIC seactl_run seactl_hal_sim seactl_hal_epos PRIVATE seactl_warnings)

# The CAN frame bus: SocketCAN and the unix-socket hub that keeps its semantics.
add_library(seactl_hal_can can/src/can_bus.cpp can/src/can_hub.cpp)
target_include_directories(seactl_hal_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/can/include)
target_link_libraries(seactl_hal_can PRIVATE seactl_warnings)

# The CANopen subset (CiA 301 master and server side, CiA 402 state machine).
add_library(seactl_hal_canopen
  canopen/src/frames.cpp
  canopen/src/sdo.cpp
  canopen/src/sdo_client.cpp
  canopen/src/pdo.cpp
  canopen/src/cia402.cpp
  canopen/src/device_description.cpp
  canopen/src/sdo_plan.cpp
  canopen/src/sync_answers.cpp
)
target_include_directories(seactl_hal_canopen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/canopen/include)
target_link_libraries(seactl_hal_canopen PUBLIC seactl_hal_can PRIVATE seactl_warnings)

# The EPOS backend (CiA 402 over the CANopen master) and the virtual EPOS4 (over the sim plant).
add_library(seactl_hal_epos epos/src/epos_objects.cpp epos/src/epos_backend.cpp epos/src/epos_homing.cpp
  epos/src/virtual_epos.cpp epos/src/virtual_epos_homing.cpp epos/src/epos_torque_axis.cpp
  epos/src/virtual_rotary_drive.cpp epos/src/epos_device_tables.cpp epos/src/epos_startup.cpp)
target_include_directories(seactl_hal_epos PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/epos/include)
target_link_libraries(seactl_hal_epos PUBLIC seactl_hal_canopen seactl_hal_sim PRIVATE seactl_warnings)
