# Runs kintraj_capture (PROG) with ARGS (|-separated) where no OpenNI2 device exists and
# checks: exit code 2, MESSAGE on stderr, and that it returns within 60 s (never hangs).
string(REPLACE "|" ";" _args "${ARGS}")
execute_process(COMMAND "${PROG}" ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
message(STATUS "exit ${rc}\nstdout: ${out}\nstderr: ${err}")
if(NOT rc STREQUAL "2")
  message(FATAL_ERROR "expected exit code 2, got '${rc}'")
endif()
if(NOT err MATCHES "${MESSAGE}")
  message(FATAL_ERROR "stderr does not contain '${MESSAGE}'")
endif()
