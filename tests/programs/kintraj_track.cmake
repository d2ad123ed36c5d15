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
  include("${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/cli_tests.cmake")
  set(_kt_seq "${CMAKE_CURRENT_SOURCE_DIR}/programs/data")
  set(_kt_out "${CMAKE_CURRENT_BINARY_DIR}/kintraj_track_cli.csv")
  kintraj_cli_tests(kintraj_track
    HELP_REGEX "--track-stride INT=5.*--track-length INT=15.*--flow-preset TEXT:\\{fast,realtime,balanced,accurate\\}=balanced"
    TYPO --sequence ${_kt_seq} --out ${_kt_out} --lenght 3  TYPO_REGEX "unknown option '--lenght'"
    ENUM --sequence ${_kt_seq} --out ${_kt_out} --flow-preset=quick  ENUM_REGEX "--flow-preset: unknown preset 'quick' \\(expected fast, realtime, balanced or accurate\\)"
    MISSING --sequence ${CMAKE_CURRENT_BINARY_DIR}/no_such_sequence --out ${_kt_out}
    MISSING_REGEX "--sequence: .*no_such_sequence: sequence folder not found")
endif()
