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
  model/signal_profile.cpp
  model/linear_discretization.cpp
  model/transfer_function.cpp
  model/srpar_transfer_function.cpp
  model/srpar_design_model.cpp
  model/rotary_joint_transfer_function.cpp
)
target_include_directories(seactl_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(seactl_core
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE seactl_warnings urdfdom::urdfdom_model)
