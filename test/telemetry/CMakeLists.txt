# Telemetry tests (owned by the telemetry work).
#
#   seactl_telemetry_ring_tests    TelemetryRing.*, TelemetryChannels.*, TelemetryThread.*
#   seactl_telemetry_alloc_tests   TelemetryAllocation.* (own binary: replaces operator new)
#   seactl_telemetry_lcm_tests     TelemetryLcm.* (memq:// round trip, file:// log)
#   telemetry.python_decode        tools/telemetry/decode_log.py on a log written by
#                                  telemetry.python_decode.write_log (fixture)
#   telemetry.live_view_file/udpm  tools/telemetry/live_view.py headless, on a growing log and
#                                  over UDP multicast in a namespace (root)
#   telemetry.udpm_no_loss         10,000 samples over UDP multicast at 1 kHz inside a private
#                                  network namespace (needs root; fails, does not skip, without)
# Run them all: ctest -R '[Tt]elemetry'

seactl_test(seactl_telemetry_ring_tests SOURCES spsc_ring_test.cpp LIBS seactl_telemetry)
seactl_test(seactl_telemetry_alloc_tests
  SOURCES telemetry_allocation_test.cpp ../support/counting_allocator.cpp LIBS seactl_telemetry)
# See test/CMakeLists.txt: GCC 12's false mismatched-new-delete on the replacement allocator.
target_compile_options(seactl_telemetry_alloc_tests PRIVATE -Wno-mismatched-new-delete)
seactl_test(seactl_telemetry_lcm_tests SOURCES lcm_telemetry_test.cpp LIBS seactl_telemetry)

# The publisher program of the UDP and Python tests (any LCM URL).
add_executable(seactl_telemetry_udpm_publisher telemetry_publisher_main.cpp)
target_link_libraries(seactl_telemetry_udpm_publisher PRIVATE seactl_telemetry seactl_warnings)

# The system python3 on PATH (what `command -v python3` gives); stdlib only.
find_program(SEACTL_PYTHON3 python3 REQUIRED)
set(seactl_decode_log ${PROJECT_SOURCE_DIR}/tools/telemetry/decode_log.py)
get_property(seactl_lcm_python_dir GLOBAL PROPERTY SEACTL_LCM_PYTHON_DIR)

set(seactl_decode_dir ${CMAKE_CURRENT_BINARY_DIR}/python_decode)
file(MAKE_DIRECTORY ${seactl_decode_dir})
add_test(NAME telemetry.python_decode.write_log
  COMMAND seactl_telemetry_udpm_publisher --url "file://${seactl_decode_dir}/decode.lcmlog?mode=w"
          --count 1000 --period-us 0 --skip 100 --skip 500 --skip 501 --status-every 100 --event-every 250)
set_tests_properties(telemetry.python_decode.write_log PROPERTIES
  FIXTURES_SETUP seactl_telemetry_decode_log TIMEOUT 30)
add_test(NAME telemetry.python_decode
  COMMAND ${SEACTL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_decode_log.py
          ${seactl_decode_log} ${seactl_decode_dir}/decode.lcmlog)
set_tests_properties(telemetry.python_decode PROPERTIES
  FIXTURES_REQUIRED seactl_telemetry_decode_log
  ENVIRONMENT "PYTHONPATH=${seactl_lcm_python_dir};PYTHONDONTWRITEBYTECODE=1"
  PASS_REGULAR_EXPRESSION "all decode_log.py checks passed"
  TIMEOUT 60)

add_test(NAME telemetry.udpm_no_loss
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/udpm_no_loss.sh
          $<TARGET_FILE:seactl_telemetry_udpm_publisher> ${seactl_decode_log} ${seactl_lcm_python_dir} 10000)
set_tests_properties(telemetry.udpm_no_loss PROPERTIES
  TIMEOUT 60 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "udpm_no_loss: PASS")

# The plotting and CSV tools on an experiment's own log (needs the project .venv: matplotlib).
add_test(NAME telemetry.plot_and_csv COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_and_csv.sh
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.plot_and_csv PROPERTIES TIMEOUT 120)

# The live view, headless: tailing a log being written, and over UDP multicast in a namespace
# (root, like telemetry.udpm_no_loss); the last frame must be a real PNG (needs the .venv).
add_test(NAME telemetry.live_view_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh file
  $<TARGET_FILE:seactl> ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.live_view_file PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "live_view: PASS")
add_test(NAME telemetry.live_view_udpm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_view.sh udpm
  $<TARGET_FILE:seactl_telemetry_udpm_publisher> ${PROJECT_SOURCE_DIR})
set_tests_properties(telemetry.live_view_udpm PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
  PASS_REGULAR_EXPRESSION "live_view: PASS")
