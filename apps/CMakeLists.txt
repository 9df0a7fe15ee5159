add_executable(seactl
  seactl/main.cpp
  seactl/sim_run.cpp
)
target_link_libraries(seactl PRIVATE seactl_core seactl_hal_sim seactl_warnings)
