function(seactl_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main seactl_warnings)
  target_compile_definitions(${name} PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

seactl_test(seactl_config_tests
  SOURCES config/config_errors_test.cpp config/config_node_test.cpp config/urdf_test.cpp
          config/input_limits_test.cpp config/physical_ranges_test.cpp
          config/run_ranges_test.cpp config/gain_table_file_test.cpp config/prescription_test.cpp
          config/config_trace_test.cpp
  LIBS seactl_core)
seactl_test(seactl_config_output_tests SOURCES config/telemetry_inputs_test.cpp LIBS seactl_core)
seactl_test(seactl_config_fuzz_tests SOURCES config/config_fuzz_test.cpp LIBS seactl_backends)
seactl_test(seactl_model_tests
  SOURCES model/transfer_function_test.cpp model/signal_profile_test.cpp model/state_space_test.cpp
          model/braking_profile_test.cpp model/minimum_jerk_move_test.cpp
  LIBS seactl_core)
seactl_test(seactl_control_tests
  SOURCES control/rrdmjls_test.cpp control/srpar_design_model_test.cpp
          control/mode_detector_test.cpp control/mode_dwell_filter_test.cpp
          control/impedance_law_test.cpp control/virtual_wall_test.cpp
          control/force_controller_test.cpp control/discrete_filter_test.cpp
          control/sea_tuning_rules_test.cpp control/sea_cascade_test.cpp
          control/rrdmjls_rig_design_test.cpp control/srpar_resume_test.cpp
          control/load_reference_model_test.cpp control/velocity_loop_inverse_test.cpp
          control/drive_lag_compensator_test.cpp
  LIBS seactl_core)
# Its own binary: it replaces the global operator new.
seactl_test(seactl_allocation_tests SOURCES control/allocation_test.cpp support/counting_allocator.cpp
  LIBS seactl_experiments seactl_backends)
# GCC 12 at -O2 sees gtest's `new TestClass` inlined against the malloc-based replacement
# operator delete and warns of a mismatch that is not one (both sides are the replacements).
target_compile_options(seactl_allocation_tests PRIVATE -Wno-mismatched-new-delete)
seactl_test(seactl_experiment_tests SOURCES experiments/closed_loop_test.cpp experiments/small_signal_check_test.cpp experiments/trapezoid_test.cpp
  experiments/rig_design_test.cpp
  experiments/frequency_response_test.cpp
  experiments/hinf_rig_test.cpp
  experiments/detection_test.cpp
  experiments/watchdog_closed_loop_test.cpp
  experiments/virtual_wall_run_test.cpp
  experiments/rotary_prescription_run_test.cpp
  experiments/simulated_plant_test.cpp
  identification/drive_identification_test.cpp
  identification/design_from_identification_test.cpp
  identification/closed_loop_verification_test.cpp
  identification/link_load_fit_test.cpp
  identification/rotary_verification_test.cpp
  identification/patient_identification_test.cpp
  LIBS seactl_experiments)
seactl_test(seactl_loop_tests
  SOURCES loop/executor_test.cpp loop/supervisor_test.cpp loop/watchdog_test.cpp loop/stop_kind_test.cpp
          loop/emergency_stop_test.cpp loop/stop_per_fault_test.cpp loop/prescription_limits_test.cpp
  LIBS seactl_backends)
seactl_test(seactl_hal_tests
  SOURCES hal/log_taper_test.cpp hal/lifecycle_test.cpp hal/sim_drive_test.cpp
  LIBS seactl_hal_sim)
seactl_test(seactl_sim_tests
  SOURCES sim/srpar_plant_test.cpp sim/srpar_backend_test.cpp sim/rotary_joint_test.cpp
          sim/srpar_rig_drive_test.cpp
  LIBS seactl_hal_sim)

if(SEACTL_BUILD_BENCHMARKS)
  add_executable(seactl_sim_benchmark bench/sim_benchmark.cpp)
  target_link_libraries(seactl_sim_benchmark PRIVATE seactl_hal_sim benchmark::benchmark seactl_warnings)
  target_compile_definitions(seactl_sim_benchmark PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  add_executable(seactl_controller_benchmark bench/controller_benchmark.cpp)
  target_link_libraries(seactl_controller_benchmark PRIVATE seactl_run
    benchmark::benchmark seactl_warnings)
  target_compile_definitions(seactl_controller_benchmark PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  add_executable(seactl_commissioning_benchmark bench/commissioning_benchmark.cpp)
  target_link_libraries(seactl_commissioning_benchmark PRIVATE seactl_experiments
    benchmark::benchmark seactl_warnings)
  target_compile_definitions(seactl_commissioning_benchmark PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()

# The program itself: exit codes, messages and a figure of each, as a user sees them
# (expect.sh checks the exit code, a pattern and, for --json, that the output is valid JSON).
set(SEACTL_EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/apps/expect.sh)
set(CFG ${PROJECT_SOURCE_DIR}/config)
function(seactl_cli_test name exit_code pattern kind)
  add_test(NAME ${name} COMMAND ${SEACTL_EXPECT} ${exit_code} ${pattern} ${kind}
    $<TARGET_FILE:seactl> ${ARGN})
endfunction()
# 10 s at 1 kHz plus the stop; the rotary joint's 7 s trapezoid under the cascade likewise.
# The run's 10 s, then the compliant stop at its end (the ankle released, then rest: < 1 s).
seactl_cli_test(cli.run_default_srpar 0 "\"controller\":\"rrdmjls\",\"cycles\":10[0-9][0-9][0-9],.*\"stop\":{\"first\":\"compliant stop\",\"done\":\"compliant stop\",\"compliant_timed_out\":false.*\"completed\":true" json
  run --config ${CFG}/srpar/run_default.yaml --json)
seactl_cli_test(cli.run_default_fourbythree 0 "\"controller\":\"cascade\",\"cycles\":70[0-9][0-9],.*\"completed\":true" json
  run --config ${CFG}/fourbythree/run_default.yaml --json)
# seactl identify (issue 21, item 1): the shipped rig in real time, its figures and the delay
# split of the shipped design; the rotary joint not built yet; an output never over an input.
seactl_cli_test(cli.identify_srpar 0 "\"identify\":\"srpar\",\"limits_bound\":false,.*\"drive_delay_samples\":2,.*\"spring_stiffness_n_m\":\\{\"value\":3[12][0-9][0-9][0-9][0-9]" json
  identify --config ${CFG}/srpar/run_default.yaml --json)
set_tests_properties(cli.identify_srpar PROPERTIES TIMEOUT 120)
add_test(NAME identify.file_and_plot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/identify_plot.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(identify.file_and_plot PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "identify_plot: PASS")
add_test(NAME identify.verify_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/verify_cli.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(identify.verify_cli PROPERTIES TIMEOUT 180
  PASS_REGULAR_EXPRESSION "verify_cli: PASS")
add_test(NAME identify.rotary_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/identify_rotary.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(identify.rotary_cli PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "identify_rotary: PASS")
# Issue 21's goal table: seven plants the shipped design has not seen, identify, design, run,
# verify, force steps (tools/identify/commissioning_goals.sh; the goals still open are listed).
add_test(NAME identify.commissioning_goals
  COMMAND ${PROJECT_SOURCE_DIR}/tools/identify/commissioning_goals.sh $<TARGET_FILE:seactl>
          ${CMAKE_CURRENT_BINARY_DIR}/commissioning_goals --check)
set_tests_properties(identify.commissioning_goals PROPERTIES TIMEOUT 600
  PASS_REGULAR_EXPRESSION "commissioning_goals: PASS")
add_test(NAME identify.patient_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/identify_patient.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(identify.patient_cli PROPERTIES TIMEOUT 180
  PASS_REGULAR_EXPRESSION "identify_patient: PASS")
add_test(NAME identify.design_from_identification
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/design_from_identification.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(identify.design_from_identification PROPERTIES TIMEOUT 180
  PASS_REGULAR_EXPRESSION "design_from_identification: PASS")
# A slow drive (the velocity loop x0.3) compensated to the design's drive: identify, design,
# run, verify, and the table's digest over the compensation.
add_test(NAME identify.drive_compensation
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/identification/drive_compensation.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(identify.drive_compensation PROPERTIES TIMEOUT 180
  PASS_REGULAR_EXPRESSION "drive_compensation: PASS")
seactl_cli_test(cli.verify_rotary 0 "PASS: the joint's loop is the one its gains predict" text
  verify --config ${CFG}/fourbythree/run_default.yaml)
seactl_cli_test(cli.verify_rotary_rms 2 "--rms: expected a number in \\[0.0025, 0.05\\] rad \\(the link's multisine\\), got '5'" text
  verify --config ${CFG}/fourbythree/run_default.yaml --rms 5)
seactl_cli_test(cli.verify_srpar_preload 2 "--preload is the rotary joint's" text
  verify --config ${CFG}/srpar/run_default.yaml --preload 5)
seactl_cli_test(cli.identify_out_over_an_input 2 "platform.yaml" text
  identify --config ${CFG}/srpar/run_default.yaml --out ${CFG}/srpar/platform.yaml)
seactl_cli_test(cli.no_config_exits_2 2 "needs --config FILE" text run)
seactl_cli_test(cli.help 0 "check-config" text --help)
seactl_cli_test(cli.check_config_ok 0 "ok \\(srpar rig, sim backend, 1000 Hz\\)" text
  check-config --config ${CFG}/srpar/run_default.yaml)
# check-config --print: every value with its unit and file (issue 23, item 5), the supervisor's
# derived limits; a flag of check-config only.
seactl_cli_test(cli.check_config_print_values 0 "^    impedance\\.stiffness +15 N m/rad$" text
  check-config --config ${CFG}/srpar/run_default.yaml --print)
seactl_cli_test(cli.check_config_print_limits 0 "^      current RMS limit +11\\.54 A$" text
  check-config --config ${CFG}/srpar/run_default.yaml --print)
seactl_cli_test(cli.check_config_print_json 0 "\"key\":\"impedance\\.stiffness\",\"value\":\"15\",\"unit\":\"N m/rad\",\"default\":false" json
  check-config --config ${CFG}/srpar/run_default.yaml --print --json)
seactl_cli_test(cli.print_is_check_configs_only 2 "--print is not an option of 'run'" text
  run --config ${CFG}/srpar/run_default.yaml --print)
seactl_cli_test(cli.check_config_error_json 2 "\"ok\":false,\"error\":\"config\"" json
  check-config --config ${CFG}/srpar/patients/table1_subject.yaml --json)
seactl_cli_test(cli.design_rrdmjls 0 "\"ok\":true,\"converged\":true" json
  design rrdmjls --config ${CFG}/srpar/design_rrdmjls.yaml --json)
seactl_cli_test(cli.design_rrdmjls_rig 0 "\"ok\":true,\"converged\":true.*\"predicted\":\\{\"fixed\"" json
  design rrdmjls --config ${CFG}/srpar/design_rrdmjls_rig.yaml --json)
seactl_cli_test(cli.design_rrdmjls_rig_sweep 0 "\"sweep\":\\[\\{\"scale\":0.01,\"mode\":\"fixed\",\"converged\":true" json
  design rrdmjls --config ${CFG}/srpar/design_rrdmjls_rig.yaml --sweep --json)
seactl_cli_test(cli.design_rrdmjls_sweep_needs_the_rig_design 2 "--sweep needs a design with plant: srpar_rig" text
  design rrdmjls --config ${CFG}/srpar/design_rrdmjls.yaml --sweep)
# The shipped rig table is what its design writes today (a design change without a new table
# would otherwise be caught only by the hash check at load).
add_test(NAME design.shipped_rig_table_is_current
  COMMAND bash -c "out=$(mktemp) && $<TARGET_FILE:seactl> design rrdmjls --config ${CFG}/srpar/design_rrdmjls_rig.yaml --out $out >/dev/null && cmp $out ${CFG}/srpar/gains_rrdmjls_rig.yaml; rc=$?; rm -f $out; exit $rc")
seactl_cli_test(cli.design_hinf_c2d 0 "\"ok\":true" json
  design hinf --c2d --config ${CFG}/srpar/hinf_paper.yaml --json)
seactl_cli_test(cli.design_to_a_full_disk_exits_2 2 "cannot write /dev/full" text
  design rrdmjls --config ${CFG}/srpar/design_rrdmjls.yaml --out /dev/full)
# RR-DMJLS passive force steps on the default base run file: e_qc 1.82 % (8.22 % on run_paper.yaml,
# docs/reproducing-the-papers.md); under 10 % and completed.
seactl_cli_test(cli.experiment_force_steps 0 "\"e_qc_percent\":[0-9]\\.[0-9]+,.*\"completed\":true" json
  experiment force-steps --controller rrdmjls --mode passive --json)
# The user jumps at random: jumps are counted, and the run completes.
seactl_cli_test(cli.experiment_random_switching 0 "\"jumps\":[1-9][0-9]*,.*\"completed\":true" json
  experiment random-switching --controller rrdmjls --period 0.5 --seed 3 --json)
# The mode detector against the simulated patient: valid JSON with the switching block; bad
# option values are named (exit 2).
seactl_cli_test(cli.experiment_detection 0
  "\"detector\":\"impedance\".*\"switching\":\\{\"agreement\":0\\.9[0-9]+.*\"forbidden_transitions\":0,.*\"completed\":true" json
  experiment detection --seeds 2 --json)
seactl_cli_test(cli.experiment_detection_bad_detector 2 "--detector: expected paper or impedance" text
  experiment detection --detector psychic)
seactl_cli_test(cli.experiment_detection_bad_period 2 "--period: expected a number in" text
  experiment detection --period -1)
seactl_cli_test(cli.experiment_detection_bad_voluntary 2 "--voluntary: expected patient or none" text
  experiment detection --voluntary maybe)
# An experiment's JSON carries the run session's block: supervisor, timing, figures.
seactl_cli_test(cli.experiment_json_has_the_run_block 0
  "\"run\":\\{\"rig\":\"srpar\".*\"clock\":\"simulated\".*\"wake_latency_ns\":\\{.*\"supervisor\":\"stop requested\".*\"ground_truth\":\\{.*\"outcome\":\"completed\"" json
  experiment impedance --controller rrdmjls --bv 5 --json)
# The closed-loop force chirp (Fig. 9), one mode, the controller from the file. The product's
# at 5 N to 40 Hz: no limit binds, a bandwidth beyond the sweep (null), the peak measured. The
# paper preset's at 100 N: its idealized drive sits at the current limit for most of the sweep,
# so no figure is printed and the limits that bound are named.
seactl_cli_test(cli.experiment_force_chirp 0
  "\"controller\":\"rrdmjls\".*\"mode\":\"fixed\",\"peak_magnitude_db\":[0-9.]+,.*\"bandwidth_hz\":null.*\"small_signal\":true,\"limits_bound\":\"\".*\"completed\":true\\}\\],\"completed\":true" json
  experiment force-chirp --config ${CFG}/srpar/run_default.yaml --mode fixed --amplitude 5 --f-end 40 --json)
seactl_cli_test(cli.experiment_force_chirp_refused_where_a_limit_binds 0
  "\"mode\":\"passive\",\"peak_magnitude_db\":null,.*\"bandwidth_hz\":null.*\"small_signal\":false,\"limits_bound\":\"peak current 25.00 A, not below 100 % of the 25.00 A limit. [0-9]+ samples at the current limit.*\"completed\":true\\}\\],\"completed\":true" json
  experiment force_chirp --config ${CFG}/srpar/run_paper.yaml --mode passive --json)
seactl_cli_test(cli.experiment_impedance_chirp 0
  "\"stiffness_low_nm_rad\":1[45]\\.[0-9]+.*\"small_signal\":true.*\"completed\":true" json
  experiment impedance-chirp --config ${CFG}/srpar/run_hinf_rig.yaml --mode resistive --f-end 2 --amplitude 0.05 --json)
# A fault during a run: exit 3 with the reason.
add_test(NAME cli.fault_exits_3 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/fault_exit_3.sh
  $<TARGET_FILE:seactl> ${CFG})
add_test(NAME cli.bad_config_exits_2
  COMMAND ${CMAKE_COMMAND} -DSEACTL=$<TARGET_FILE:seactl> -DCONFIG_DIR=${PROJECT_SOURCE_DIR}/config
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_bad_config -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_config.cmake)

add_subdirectory(telemetry)
add_test(NAME cli.signal_safe_stop_srpar COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigint_safe_stop.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config srpar/run_default.yaml
  INT TERM HUP QUIT USR1 USR2 ALRM XCPU XFSZ VTALRM PROF STKFLT PWR SYS TRAP)
# The real-time tests run alone: a neighbour (the qemu of the vcan test, a sanitized build)
# stalls a non-PREEMPT_RT machine past the supervisor's staleness and heartbeat limits.
set_tests_properties(cli.signal_safe_stop_srpar PROPERTIES RUN_SERIAL TRUE)
add_test(NAME cli.signal_safe_stop_rotary COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/sigint_safe_stop.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config fourbythree/run_default.yaml INT TERM HUP)
set_tests_properties(cli.signal_safe_stop_rotary PROPERTIES RUN_SERIAL TRUE)
# Issue 22: no output replaces an input (telemetry log, --out; by device and inode), a design
# that fails its self-check writes nothing, --out only where a command writes a file.
add_test(NAME cli.outputs_spare_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/outputs_spare_inputs.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(cli.outputs_spare_inputs PROPERTIES TIMEOUT 300)
# Stdout's reader gone: no death by SIGPIPE; a run's summary goes to stderr.
add_test(NAME cli.stdout_gone_no_sigpipe COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/stdout_gone.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config)
add_test(NAME cli.bad_numeric_options_exit_2 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/apps/bad_options.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config)
# Randomized command lines against the binary (a fixed and a rotating seed, printed): no crash,
# no hang, exit 0 or 2, and an exit 2 names what was wrong. ~1 min in release.
add_test(NAME cli.argument_fuzz COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_fuzz.py
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(cli.argument_fuzz PROPERTIES TIMEOUT 1200)
# The mutation runner's own checks (tools/mutate, issue 24): its operators on sample lines, the
# seeded choice, the byte-exact restore on a temporary file. Builds nothing; ~2 s. The mutation
# run itself (tools/mutate --report ...) is too slow for CI.
add_test(NAME tools.mutate_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/mutate --self-test)
set_tests_properties(tools.mutate_self_test PROPERTIES TIMEOUT 30)
add_test(NAME layers.includes_point_one_way COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh
  ${PROJECT_SOURCE_DIR})
# The rotary joint's cascade: the tuning report and the trapezoid experiment.
seactl_cli_test(cli.design_tune 0 "\"gains\":\\{\"kp_v_nm_s_rad\":70\\.0.*\"sampled\":\\{.*\"ok\":true" json
  design tune --json)
seactl_cli_test(cli.experiment_trapezoid 0
  "\"experiment\":\"trapezoid\",\"frozen\":true.*\"run\":\\{\"rig\":\"fourbythree_joint\".*\"completed\":true\\}\\],\"completed\":true\\}" json
  experiment trapezoid --frozen --json)

# CAN transport and CANopen (issue 11).
seactl_test(seactl_can_tests SOURCES can/can_bus_test.cpp LIBS seactl_hal_can)
# The SocketCAN backend against the kernel's CAN stack, inside a VM with vcan0 (no PF_CAN here).
add_executable(seactl_socketcan_tests can/socketcan_test.cpp)
target_link_libraries(seactl_socketcan_tests PRIVATE seactl_backends GTest::gtest GTest::gtest_main seactl_warnings)
target_compile_definitions(seactl_socketcan_tests PRIVATE SEACTL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_test(NAME can.socketcan_in_vcan_vm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can/run_in_vcan_vm.sh --with ${PROJECT_SOURCE_DIR}/config --
          $<TARGET_FILE:seactl_socketcan_tests>)
set_tests_properties(can.socketcan_in_vcan_vm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
seactl_test(seactl_canopen_tests SOURCES canopen/canopen_test.cpp canopen/canopen_fuzz_test.cpp
  canopen/device_description_test.cpp canopen/cia402_table_test.cpp canopen/sync_answers_test.cpp
  LIBS seactl_hal_canopen)
seactl_test(seactl_epos_tests SOURCES epos/epos_backend_test.cpp epos/epos_homing_test.cpp
  epos/epos_device_description_test.cpp
  epos/epos_restart_test.cpp epos/epos_emergency_stop_test.cpp
  epos/epos_lost_sample_test.cpp
  LIBS seactl_backends)
# seactl identify and seactl verify over CANopen against the virtual EPOS4.
seactl_test(seactl_epos_identification_tests SOURCES epos/epos_identification_test.cpp
  epos/epos_verification_test.cpp
  epos/epos_patient_identification_test.cpp
  epos/epos_rotary_identification_test.cpp
  epos/epos_rotary_verification_test.cpp
  LIBS seactl_backends seactl_experiments)
# The rotary joint's EPOS4 in CST (mode 10): in-process and as processes.
seactl_test(seactl_epos_torque_tests SOURCES epos/epos_torque_axis_test.cpp
  LIBS seactl_backends seactl_experiments)
add_test(NAME epos.rotary_cst_processes_end_to_end
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/epos_rotary_processes.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/epos_rotary_processes)
set_tests_properties(epos.rotary_cst_processes_end_to_end PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
# The same three processes held up together, often (test/support/freeze_processes.cpp): the
# answers still reach the SYNC they answer
# (hal/canopen/include/seactl/hal/canopen/sync_answers.h). Needs the .venv.
add_executable(seactl_freeze_processes support/freeze_processes.cpp)
target_link_libraries(seactl_freeze_processes PRIVATE seactl_warnings)
add_test(NAME epos.rotary_cst_processes_frozen
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/epos_freezes.sh $<TARGET_FILE:seactl>
          $<TARGET_FILE:seactl_freeze_processes> ${PROJECT_SOURCE_DIR}/config
          ${CMAKE_CURRENT_BINARY_DIR}/epos_freezes ${PROJECT_SOURCE_DIR})
set_tests_properties(epos.rotary_cst_processes_frozen PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
add_test(NAME epos.processes_end_to_end_and_sigkill
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/epos_processes.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/epos_processes)
set_tests_properties(epos.processes_end_to_end_and_sigkill PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
add_test(NAME epos.python_canopen_master_drives_virtual_epos
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/canopen_peer.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/canopen_peer)
set_tests_properties(epos.python_canopen_master_drives_virtual_epos PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
# seactl's master against python-canopen's LocalNode with maxon's own EPOS4 / EPOS2 object
# dictionary (tools/canopen_peer/strict_epos.py): skipped (77) where maxon's files are not at hand.
add_test(NAME epos.strict_drive_with_maxons_dictionary
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/epos/strict_drive.sh $<TARGET_FILE:seactl>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/strict_drive)
set_tests_properties(epos.strict_drive_with_maxons_dictionary PROPERTIES SKIP_RETURN_CODE 77
  TIMEOUT 300 RUN_SERIAL TRUE)
seactl_test(seactl_estimation_tests SOURCES estimation/link_inertia_estimator_test.cpp
  estimation/ankle_impedance_estimator_test.cpp estimation/sampled_rate_test.cpp
  LIBS seactl_hal_sim)
seactl_cli_test(cli.help_lists_can_commands 0 "seactl canhub PATH" text help)
seactl_cli_test(cli.virtual_epos_bad_fault_is_named 2 "--fault: fault 'explode@1': expected drop-tpdo" text
  virtual-epos --bus unix:/tmp/x.sock --fault explode@1)
seactl_cli_test(cli.virtual_epos_bad_bus_is_named 2 "--bus: expected 'unix:PATH' or 'socketcan:IFACE', got 'can0'" text
  virtual-epos --bus can0)
seactl_cli_test(cli.canhub_needs_a_path 2 "'canhub' needs the socket path" text canhub)

# The reproduction report (tools/report.sh's generator), twice: every experiment and figure,
# reproducible byte for byte (needs the project .venv: matplotlib).
add_test(NAME report.smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/report_smoke.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(report.smoke PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "report_smoke: PASS")
# Issue 22: the hazard list in docs/safety.md names only tests that exist.
add_test(NAME docs.safety_names_existing_tests
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/safety_tests_exist.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# Issue 23: the README (at most 200 lines) and docs/ name only commands the binary lists, paths
# that exist and links that resolve; the configuration reference's key table is the loaders'.
add_test(NAME docs.names_exist
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_names_exist.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:seactl>)
set_tests_properties(docs.names_exist PROPERTIES PASS_REGULAR_EXPRESSION "^ok: ")

# The install a rig PC uses: cmake --install into a staging root, the installed program on its
# installed configuration, the tools with a plain python3, the systemd unit (systemd-analyze
# verify), the Debian package (cpack -G DEB).
add_test(NAME install.tree_package_and_unit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/install_test)
set_tests_properties(install.tree_package_and_unit PROPERTIES TIMEOUT 180)
# No generated file (a log, a build product, a package) is tracked by git.
add_test(NAME repo.no_generated_files_tracked
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo/no_generated_files.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo.no_generated_files_tracked PROPERTIES SKIP_RETURN_CODE 77)
