# kintraj_msrc12: bad input exits non-zero naming the file; the shared subset converts.
if(TARGET kintraj_msrc12)
  add_test(NAME programs.kintraj_msrc12_bad_input
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_msrc12> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/msrc12-bad
            -DMODE=bad -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/run_kintraj_msrc12.cmake)
  set_tests_properties(programs.kintraj_msrc12_bad_input PROPERTIES TIMEOUT 60 LABELS programs)
  include("${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/cli_tests.cmake")
  set(_km_args --data ${CMAKE_CURRENT_SOURCE_DIR}/programs/data --out ${CMAKE_CURRENT_BINARY_DIR}/msrc12-cli)
  kintraj_cli_tests(kintraj_msrc12
    HELP_REGEX "--cut-frames TEXT:BEFORE,AFTER=30,30.*--joints TEXT:\\{all,upper\\}=all"
    TYPO ${_km_args} --joint upper  TYPO_REGEX "unknown option '--joint'"
    ENUM ${_km_args} --joints lower  ENUM_REGEX "--joints: 'lower' is not one of \\{all,upper\\}"
    MISSING --data ${CMAKE_CURRENT_BINARY_DIR}/no_msrc12_data --out ${CMAKE_CURRENT_BINARY_DIR}/msrc12-cli
    MISSING_REGEX "--data: .*no_msrc12_data: data folder not found")
  if(EXISTS "${KINTRAJ_DATA_DIR}/msrc12-subset/data")
    add_test(NAME programs.kintraj_msrc12_subset
      COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_msrc12> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/msrc12-subset
              -DDATA=${KINTRAJ_DATA_DIR}/msrc12-subset/data -DMODE=subset
              -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/run_kintraj_msrc12.cmake)
    set_tests_properties(programs.kintraj_msrc12_subset PROPERTIES TIMEOUT 300 LABELS programs)
  endif()
endif()
