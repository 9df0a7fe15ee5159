# The controller core: configuration, models, control laws and their design, estimation, the
# rig loop and its supervisor. It includes no HAL backend: the loop sees HAL interfaces only.
add_library(seactl_core
  config/config_node.cpp
  config/config_trace.cpp
  config/input_file.cpp
  config/srpar_platform.cpp
  config/patient.cpp
  config/prescription.cpp
  config/rotary_prescription.cpp
  config/rotary_joint.cpp
  config/urdf_model.cpp
  config/run_config.cpp
  config/epos_homing_config.cpp
  config/telemetry_url.cpp
  config/file_identity.cpp
  config/identification_file.cpp
  config/rrdmjls_design_config.cpp
  config/rrdmjls_gain_table_file.cpp
  config/rrdmjls_rig_rows.cpp
  config/discrete_filter_file.cpp
  control/rrdmjls_design.cpp
  control/steady_state_kalman.cpp
  control/mjls_stability.cpp
  control/rrdmjls_force_controller.cpp
  control/load_reference_model.cpp
  control/drive_lag_compensator.cpp
  control/velocity_loop_inverse.cpp
  control/rrdmjls_rig_force_controller.cpp
  control/rrdmjls_rig_loop_analysis.cpp
  control/mode_detector.cpp
  control/impedance_mode_detector.cpp
  control/impedance_law.cpp
  control/virtual_wall.cpp
  control/discrete_filter.cpp
  control/srpar_controller.cpp
  control/sea_tuning_rules.cpp
  control/sea_cascade_law.cpp
  control/sea_loop_analysis.cpp
  control/rotary_joint_controller.cpp
  estimation/srpar_estimator.cpp
  estimation/rotary_joint_estimator.cpp
  estimation/sampled_rate.cpp
  estimation/link_inertia_estimator.cpp
  estimation/ankle_impedance_estimator.cpp
  estimation/patient_torque_observer.cpp
  loop/latency_histogram.cpp
  loop/loop_clock.cpp
  loop/realtime.cpp
  loop/loop_watchdogs.cpp
  loop/supervisor.cpp
  loop/rig_loop.cpp
  loop/run_metrics.cpp
  model/signal_profile.cpp
  model/linear_discretization.cpp
  model/transfer_function.cpp
  model/srpar_transfer_function.cpp
  model/srpar_design_model.cpp
  model/srpar_rig_design_model.cpp
  model/state_space.cpp
  model/rotary_joint_transfer_function.cpp
  identification/multisine.cpp
  identification/line_response.cpp
  identification/drive_response_fit.cpp
  identification/impedance_fit.cpp
  identification/motor_load_fit.cpp
  identification/link_load_fit.cpp
  identification/motor_friction_fit.cpp
  model/braking_profile.cpp
  model/minimum_jerk_move.cpp
  model/trapezoid_trajectory.cpp
)
target_include_directories(seactl_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seactl_core
  PUBLIC Eigen3::Eigen yaml-cpp seactl_hal
  PRIVATE seactl_warnings urdfdom::urdfdom_model)
add_subdirectory(telemetry)

# The run session: start-up, real time, clock, signals, the rig loop, safe stop, summary. On a
# backend it is given; the core and the telemetry below it.
add_library(seactl_run
  run/run_session.cpp
  run/supervisor_limits.cpp
)
target_link_libraries(seactl_run PUBLIC seactl_core seactl_telemetry PRIVATE seactl_warnings)

# The paper's experiments: run configurations plus metrics, run through seactl_backends.
add_library(seactl_experiments
  experiments/srpar_trace.cpp
  experiments/srpar_experiments.cpp
  experiments/detection_experiment.cpp
  experiments/trapezoid_experiment.cpp
  experiments/frequency_response.cpp
  experiments/chirp_experiments.cpp
  experiments/closed_loop_verification.cpp
  experiments/rotary_verification.cpp
  experiments/verified_line.cpp
  experiments/small_signal_check.cpp
  experiments/nyquist_curves.cpp
  experiments/drive_identification.cpp
  experiments/patient_identification.cpp
  experiments/rotary_identification.cpp
)
target_link_libraries(seactl_experiments PUBLIC seactl_run seactl_backends PRIVATE seactl_warnings)
