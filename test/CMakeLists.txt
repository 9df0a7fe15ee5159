function(seactl_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main seactl_warnings)
  target_compile_definitions(${name} PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

seactl_test(seactl_config_tests
  SOURCES config/config_errors_test.cpp config/config_node_test.cpp config/urdf_test.cpp
  LIBS seactl_core)
seactl_test(seactl_model_tests
  SOURCES model/transfer_function_test.cpp model/signal_profile_test.cpp
  LIBS seactl_core)
seactl_test(seactl_control_tests
  SOURCES control/rrdmjls_test.cpp control/srpar_design_model_test.cpp
          control/mode_detector_test.cpp control/impedance_law_test.cpp
          control/force_controller_test.cpp control/discrete_filter_test.cpp
  LIBS seactl_core)
# Its own binary: it replaces the global operator new.
seactl_test(seactl_allocation_tests SOURCES control/allocation_test.cpp support/counting_allocator.cpp
  LIBS seactl_experiments seactl_backends)
# GCC 12 at -O2 sees gtest's `new TestClass` inlined against the malloc-based replacement
# operator delete and warns of a mismatch that is not one (both sides are the replacements).
target_compile_options(seactl_allocation_tests PRIVATE -Wno-mismatched-new-delete)
seactl_test(seactl_experiment_tests SOURCES experiments/closed_loop_test.cpp
  LIBS seactl_experiments)
seactl_test(seactl_loop_tests
  SOURCES loop/executor_test.cpp loop/supervisor_test.cpp
  LIBS seactl_backends)
seactl_test(seactl_hal_tests
  SOURCES hal/log_taper_test.cpp hal/lifecycle_test.cpp hal/sim_drive_test.cpp
  LIBS seactl_hal_sim)
seactl_test(seactl_sim_tests
  SOURCES sim/srpar_plant_test.cpp sim/srpar_backend_test.cpp sim/rotary_joint_test.cpp
  LIBS seactl_hal_sim)

# The program itself: exit codes and messages a user sees.
add_test(NAME cli.run_default_srpar
  COMMAND seactl run --config ${PROJECT_SOURCE_DIR}/config/srpar/run_default.yaml --json)
set_tests_properties(cli.run_default_srpar PROPERTIES PASS_REGULAR_EXPRESSION "\"completed\":true")
add_test(NAME cli.run_default_fourbythree
  COMMAND seactl run --config ${PROJECT_SOURCE_DIR}/config/fourbythree/run_default.yaml --json)
set_tests_properties(cli.run_default_fourbythree PROPERTIES PASS_REGULAR_EXPRESSION "\"completed\":true")
add_test(NAME cli.bad_config_exits_2
  COMMAND ${CMAKE_COMMAND} -DSEACTL=$<TARGET_FILE:seactl> -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/config
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_config -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_config.cmake)
add_test(NAME cli.no_config_exits_2 COMMAND seactl run)
set_tests_properties(cli.no_config_exits_2 PROPERTIES PASS_REGULAR_EXPRESSION "needs --config FILE")
add_test(NAME cli.help COMMAND seactl --help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "check-config")

if(SEACTL_BUILD_BENCHMARKS)
  add_executable(seactl_sim_benchmark bench/sim_benchmark.cpp)
  target_link_libraries(seactl_sim_benchmark PRIVATE seactl_hal_sim benchmark::benchmark seactl_warnings)
  target_compile_definitions(seactl_sim_benchmark PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  add_executable(seactl_controller_benchmark bench/controller_benchmark.cpp)
  target_link_libraries(seactl_controller_benchmark PRIVATE seactl_run
    benchmark::benchmark seactl_warnings)
  target_compile_definitions(seactl_controller_benchmark PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()

add_test(NAME cli.design_rrdmjls COMMAND seactl design rrdmjls
  --config ${PROJECT_SOURCE_DIR}/config/srpar/design_rrdmjls.yaml --json)
set_tests_properties(cli.design_rrdmjls PROPERTIES PASS_REGULAR_EXPRESSION "\"ok\":true,\"converged\":true")
add_test(NAME cli.design_hinf_c2d COMMAND seactl design hinf --c2d
  --config ${PROJECT_SOURCE_DIR}/config/srpar/hinf_paper.yaml --json)
set_tests_properties(cli.design_hinf_c2d PROPERTIES PASS_REGULAR_EXPRESSION "\"ok\":true")
add_test(NAME cli.experiment_force_steps COMMAND seactl experiment force-steps
  --controller rrdmjls --mode passive --json)
set_tests_properties(cli.experiment_force_steps PROPERTIES PASS_REGULAR_EXPRESSION "\"completed\":true")
add_test(NAME cli.run_default_rrdmjls_impedance
  COMMAND seactl run --config ${PROJECT_SOURCE_DIR}/config/srpar/run_default.yaml --json)
set_tests_properties(cli.run_default_rrdmjls_impedance PROPERTIES PASS_REGULAR_EXPRESSION "\"controller\":\"rrdmjls\".*\"completed\":true")
add_subdirectory(telemetry)
add_test(NAME cli.signal_safe_stop_srpar COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigint_safe_stop.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config srpar/run_default.yaml
  INT TERM HUP QUIT USR1 USR2 ALRM)
add_test(NAME cli.signal_safe_stop_rotary COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigint_safe_stop.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config fourbythree/run_default.yaml INT TERM HUP)
add_test(NAME cli.bad_numeric_options_exit_2 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_options.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config)
add_test(NAME layers.includes_point_one_way COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh
  ${PROJECT_SOURCE_DIR})
# An experiment's JSON carries the run session's block: supervisor, timing, figures.
add_test(NAME cli.experiment_json_has_the_run_block COMMAND seactl experiment impedance
  --controller rrdmjls --bv 5 --json)
set_tests_properties(cli.experiment_json_has_the_run_block PROPERTIES PASS_REGULAR_EXPRESSION
  "\"run\":{\"rig\":\"srpar\".*\"clock\":\"simulated\".*\"wake_latency_ns\":{.*\"supervisor\":\"stop requested\".*\"ground_truth\":{.*\"outcome\":\"completed\"")
add_test(NAME cli.experiment_random_switching COMMAND seactl experiment random-switching
  --controller rrdmjls --period 0.5 --seed 3 --json)
set_tests_properties(cli.experiment_random_switching PROPERTIES PASS_REGULAR_EXPRESSION "\"completed\":true")

# CAN transport and CANopen (issue 11).
seactl_test(seactl_can_tests SOURCES can/can_bus_test.cpp LIBS seactl_hal_can)
# The SocketCAN backend against the kernel's CAN stack, inside a VM with vcan0 (no PF_CAN here).
add_executable(seactl_socketcan_tests can/socketcan_test.cpp)
target_link_libraries(seactl_socketcan_tests PRIVATE seactl_backends GTest::gtest GTest::gtest_main seactl_warnings)
target_compile_definitions(seactl_socketcan_tests PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_test(NAME can.socketcan_in_vcan_vm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can/run_in_vcan_vm.sh --with ${PROJECT_SOURCE_DIR}/config --
          $<TARGET_FILE:seactl_socketcan_tests>)
set_tests_properties(can.socketcan_in_vcan_vm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
seactl_test(seactl_canopen_tests SOURCES canopen/canopen_test.cpp canopen/canopen_fuzz_test.cpp
  LIBS seactl_hal_canopen)
seactl_test(seactl_epos_tests SOURCES epos/epos_backend_test.cpp LIBS seactl_backends)
add_test(NAME epos.processes_end_to_end_and_sigkill
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/epos_processes.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/epos_processes)
set_tests_properties(epos.processes_end_to_end_and_sigkill PROPERTIES TIMEOUT 120)
add_test(NAME epos.python_canopen_peer_both_ways
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/canopen_peer.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/canopen_peer)
set_tests_properties(epos.python_canopen_peer_both_ways PROPERTIES TIMEOUT 180)
add_test(NAME cli.help_lists_can_commands COMMAND seactl help)
set_tests_properties(cli.help_lists_can_commands PROPERTIES PASS_REGULAR_EXPRESSION "seactl canhub PATH.*seactl virtual-epos --bus")
add_test(NAME cli.virtual_epos_bad_fault_exits_2 COMMAND seactl virtual-epos --bus unix:/tmp/x.sock --fault explode@1)
set_tests_properties(cli.virtual_epos_bad_fault_exits_2 PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.virtual_epos_bad_fault_is_named COMMAND seactl virtual-epos --bus unix:/tmp/x.sock --fault explode@1)
set_tests_properties(cli.virtual_epos_bad_fault_is_named PROPERTIES PASS_REGULAR_EXPRESSION "--fault: fault 'explode@1': expected drop-tpdo")
add_test(NAME cli.virtual_epos_bad_bus_is_named COMMAND seactl virtual-epos --bus can0)
set_tests_properties(cli.virtual_epos_bad_bus_is_named PROPERTIES PASS_REGULAR_EXPRESSION "--bus: expected 'unix:PATH' or 'socketcan:IFACE', got 'can0'")
add_test(NAME cli.canhub_needs_a_path COMMAND seactl canhub)
set_tests_properties(cli.canhub_needs_a_path PROPERTIES PASS_REGULAR_EXPRESSION "'canhub' needs the socket path")
