# The seactl program: command-line parsing and printing; the run session, the backends and the
# experiments do the work.
add_executable(seactl
  seactl/main.cpp
  seactl/options.cpp
  seactl/run_command.cpp
  seactl/config_print.cpp
  seactl/summary_print.cpp
  seactl/design_command.cpp
  seactl/hinf_command.cpp
  seactl/experiment_command.cpp
  seactl/trapezoid_command.cpp
  seactl/chirp_command.cpp
  seactl/nyquist_command.cpp
  seactl/detection_command.cpp
  seactl/tune_command.cpp
  seactl/identify_command.cpp
  seactl/verify_command.cpp
  seactl/can_command.cpp
)
target_link_libraries(seactl PRIVATE seactl_experiments seactl_backends seactl_warnings)
target_compile_definitions(seactl PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
