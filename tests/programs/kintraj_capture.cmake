# kintraj_capture is built only with OpenNI2 (examples/CMakeLists.txt); building it is the
# compile test of kintraj/io/openni2.hpp.  Without a device it must say so and exit with 2.
if(NOT TARGET kintraj_capture)
  return()
endif()
add_test(NAME programs.kintraj_capture.no_device
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_capture> "-DARGS=--timeout-ms|500"
          "-DMESSAGE=^kintraj_capture: no OpenNI2 device found" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_capture_no_device.cmake")
add_test(NAME programs.kintraj_capture.missing_oni
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_capture> "-DARGS=--oni|${CMAKE_CURRENT_BINARY_DIR}/no_such.oni"
          "-DMESSAGE=no_such.oni" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_capture_no_device.cmake")
set_tests_properties(programs.kintraj_capture.no_device programs.kintraj_capture.missing_oni PROPERTIES TIMEOUT 90 LABELS programs
  # Under ASan (asan preset): OpenNI2's own leaks are suppressed (openni2_lsan.supp says why).
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_LIST_DIR}/openni2_lsan.supp")
add_test(NAME programs.kintraj_capture.rejects_bad_flag COMMAND $<TARGET_FILE:kintraj_capture> --colour red)
set_tests_properties(programs.kintraj_capture.rejects_bad_flag PROPERTIES
  PASS_REGULAR_EXPRESSION "^kintraj_capture: unknown option '--colour'" TIMEOUT 30)
# The command line (examples/common/cli.hpp).  kintraj_capture has no enumerated option; its
# bad-value case is a fractional --every (it used to run as --every 2).
include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
kintraj_cli_tests(kintraj_capture
  HELP_REGEX "--timeout-ms INT=2000.*--every INT=10.*--window-s FLOAT=2"
  TYPO --shwo  TYPO_REGEX "unknown option '--shwo'"
  MISSING --model ${CMAKE_CURRENT_BINARY_DIR}/no_model.yml  MISSING_REGEX "--model: .*no_model.yml: model file not found")
_kintraj_cli_case(kintraj_capture every_fractional 2 "" "^kintraj_capture: --every: '2.5' is not an integer" 5 --every 2.5)
