# seactl check-config on a broken copy of the default config: exit code 2, and the message names
# the file and the key.
file(REMOVE_RECURSE ${WORK})
file(COPY ${CONFIG_DIR} DESTINATION ${WORK})
file(READ ${WORK}/config/srpar/platform.yaml text)
string(REPLACE "stiffness: 320000.0" "stiffness: -320000.0" text "${text}")
file(WRITE ${WORK}/config/srpar/platform.yaml "${text}")
execute_process(COMMAND ${SEACTL} check-config --config ${WORK}/config/srpar/run_open_loop.yaml
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit code 2, got ${rc}: ${err}")
endif()
if(NOT err MATCHES "platform.yaml: key 'spring.stiffness': expected a finite number in \\[1000, 10000000\\] \\[N/m\\]")
  message(FATAL_ERROR "message does not name file and key: ${err}")
endif()
execute_process(COMMAND ${SEACTL} run --config ${WORK}/config/srpar/run_open_loop.yaml
                RESULT_VARIABLE rc2 ERROR_VARIABLE err2 OUTPUT_VARIABLE out2)
if(NOT rc2 EQUAL 2 OR out2 MATCHES "cycles")
  message(FATAL_ERROR "run on a bad config must exit 2 before running, got ${rc2}: ${out2}")
endif()
message(STATUS "ok: ${err}")
