add_library(seactl_core
  config/config_node.cpp
  config/srpar_platform.cpp
  config/patient.cpp
  config/rotary_joint.cpp
  config/urdf_model.cpp
  config/run_config.cpp
  config/rrdmjls_design_config.cpp
  control/rrdmjls_design.cpp
  control/mjls_stability.cpp
  control/rrdmjls_gain_table.cpp
  control/rrdmjls_force_controller.cpp
  control/mode_detector.cpp
  control/impedance_law.cpp
  control/discrete_filter.cpp
  estimation/srpar_estimator.cpp
  control/srpar_controller.cpp
  loop/latency_histogram.cpp
  loop/loop_clock.cpp
  loop/realtime.cpp
  loop/supervisor.cpp
  loop/srpar_rig_loop.cpp
  loop/rig_limits.cpp
  model/signal_profile.cpp
  model/linear_discretization.cpp
  model/transfer_function.cpp
  model/srpar_transfer_function.cpp
  model/srpar_design_model.cpp
  model/state_space.cpp
  model/rotary_joint_transfer_function.cpp
)
target_include_directories(seactl_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seactl_core
  PUBLIC Eigen3::Eigen yaml-cpp seactl_hal
  PRIVATE seactl_warnings urdfdom::urdfdom_model)
add_subdirectory(telemetry)
