# kintraj_msrc12: bad input exits non-zero naming the file; the shared subset converts.
if(TARGET kintraj_msrc12)
  add_test(NAME programs.kintraj_msrc12_bad_input
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_msrc12> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/msrc12-bad
            -DMODE=bad -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/run_kintraj_msrc12.cmake)
  set_tests_properties(programs.kintraj_msrc12_bad_input PROPERTIES TIMEOUT 60 LABELS programs)
  if(EXISTS "${KINTRAJ_DATA_DIR}/msrc12-subset/data")
    add_test(NAME programs.kintraj_msrc12_subset
      COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_msrc12> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/msrc12-subset
              -DDATA=${KINTRAJ_DATA_DIR}/msrc12-subset/data -DMODE=subset
              -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/run_kintraj_msrc12.cmake)
    set_tests_properties(programs.kintraj_msrc12_subset PROPERTIES TIMEOUT 300 LABELS programs)
  endif()
endif()
