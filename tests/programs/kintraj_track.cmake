# kintraj_track end to end on the Middlebury Teddy pair with its exact scene flow (skipped
# without the shared data), and its one-line errors on bad input.
if(TARGET kintraj_track)
  add_test(NAME programs.kintraj_track.teddy
    COMMAND ${CMAKE_COMMAND}
      -DPROGRAM=$<TARGET_FILE:kintraj_track>
      -DDATA_DIR=${KINTRAJ_DATA_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/programs-kintraj_track
      -P ${CMAKE_CURRENT_SOURCE_DIR}/programs/kintraj_track/run.cmake)
  set_tests_properties(programs.kintraj_track.teddy PROPERTIES TIMEOUT 120 LABELS programs SKIP_RETURN_CODE 77)
endif()
