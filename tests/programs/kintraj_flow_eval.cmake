# kintraj_flow_eval: its command line (--help is help, not a data folder), and no data path
# fixed at build time: without TEDDY_DIR and KINTRAJ_DATA_DIR it is a usage error.  The
# evaluation itself takes minutes (docs/scene_flow.md) and is not run here.
if(NOT TARGET kintraj_flow_eval)
  return()
endif()
include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
kintraj_cli_tests(kintraj_flow_eval
  HELP_REGEX "teddy_dir TEXT.*--repeat INT=3"
  TYPO ${CMAKE_CURRENT_LIST_DIR}/data --repaet 2  TYPO_REGEX "unknown option '--repaet'"
  MISSING ${CMAKE_CURRENT_BINARY_DIR}/no_such_teddy  MISSING_REGEX "no_such_teddy: data folder not found")
add_test(NAME programs.kintraj_flow_eval.no_path_no_environment
  COMMAND ${CMAKE_COMMAND} -E env --unset=KINTRAJ_DATA_DIR
          ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_flow_eval> -DEXPECT_RC=2
          "-DSTDERR_REGEX=^kintraj_flow_eval: give the Teddy folder .*KINTRAJ_DATA_DIR" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
add_test(NAME programs.kintraj_flow_eval.repeat_fractional
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_flow_eval> "-DARGS=${CMAKE_CURRENT_LIST_DIR}/data|--repeat|2.5" -DEXPECT_RC=2
          "-DSTDERR_REGEX=^kintraj_flow_eval: --repeat: '2.5' is not an integer" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
set_tests_properties(programs.kintraj_flow_eval.no_path_no_environment programs.kintraj_flow_eval.repeat_fractional
                     PROPERTIES TIMEOUT 30 LABELS programs)
