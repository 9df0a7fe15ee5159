# The closed-loop experiments, shared by the program and its tests.
add_library(seactl_experiments seactl/experiments.cpp)
target_include_directories(seactl_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/seactl)
target_link_libraries(seactl_experiments PUBLIC seactl_core seactl_hal_sim PRIVATE seactl_warnings)

add_executable(seactl
  seactl/main.cpp
  seactl/sim_run.cpp
  seactl/design_command.cpp
  seactl/hinf_command.cpp
  seactl/experiment_command.cpp
)
target_link_libraries(seactl PRIVATE seactl_experiments seactl_telemetry seactl_warnings)
target_compile_definitions(seactl PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
