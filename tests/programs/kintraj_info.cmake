# kintraj_info: its command line, and no data path fixed at build time: without --rgb/--depth
# it needs KINTRAJ_DATA_DIR (and says it reads from there) or fails with exit 2.
if(NOT TARGET kintraj_info)
  return()
endif()
include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
set(_ki_data "${CMAKE_CURRENT_LIST_DIR}/data")
kintraj_cli_tests(kintraj_info
  HELP_REGEX "--rgb TEXT.*--depth TEXT.*--camera TEXT"
  TYPO --rgb ${_ki_data}/tiny_rgb.png --depth ${_ki_data}/tiny_depth.png --verbose  TYPO_REGEX "unknown option '--verbose'"
  MISSING --rgb ${_ki_data}/no_such.png --depth ${_ki_data}/tiny_depth.png  MISSING_REGEX "--rgb: .*no_such.png: file not found")
set(_run "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
add_test(NAME programs.kintraj_info.reads_the_given_frame
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_info> "-DARGS=--rgb|${_ki_data}/tiny_rgb.png|--depth|${_ki_data}/tiny_depth.png"
          "-DSTDOUT_REGEX=tiny_rgb.png: [0-9]+x[0-9]+, [0-9.]+% of pixels with depth" -P "${_run}")
add_test(NAME programs.kintraj_info.no_path_no_environment
  COMMAND ${CMAKE_COMMAND} -E env --unset=KINTRAJ_DATA_DIR
          ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_info> -DEXPECT_RC=2 "-DSTDERR_REGEX=^kintraj_info: give --rgb .*KINTRAJ_DATA_DIR"
          -P "${_run}")
set_tests_properties(programs.kintraj_info.reads_the_given_frame programs.kintraj_info.no_path_no_environment
                     PROPERTIES TIMEOUT 30 LABELS programs)
if(EXISTS "${KINTRAJ_DATA_DIR}/middlebury-teddy/rgb1.png")
  add_test(NAME programs.kintraj_info.path_from_environment
    COMMAND ${CMAKE_COMMAND} -E env KINTRAJ_DATA_DIR=${KINTRAJ_DATA_DIR}
            ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_info> "-DSTDERR_REGEX=^kintraj_info: reading .*middlebury-teddy/rgb1.png \\(from KINTRAJ_DATA_DIR\\)"
            "-DSTDOUT_REGEX=rgb1.png: 450x375" -P "${_run}")
  set_tests_properties(programs.kintraj_info.path_from_environment PROPERTIES TIMEOUT 30 LABELS programs)
endif()
