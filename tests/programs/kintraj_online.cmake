# kintraj_online end to end on a small synthetic sequence (no camera), and bad inputs.
if(NOT TARGET kintraj_online)
  return()
endif()
add_executable(make_online_demo "${CMAKE_CURRENT_LIST_DIR}/make_online_demo.cpp")
target_link_libraries(make_online_demo PRIVATE kintraj::kintraj)
add_test(NAME programs.kintraj_online.end_to_end
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_online> -DMAKE_DATA=$<TARGET_FILE:make_online_demo>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_online_test -DEVERY=10
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_online_run.cmake")
set_tests_properties(programs.kintraj_online.end_to_end PROPERTIES TIMEOUT 400 LABELS "programs;slow")
# The model's tracking section: a model trained by kintraj_gesture with non-default tracker
# settings is tracked with them; an option given overrides them, checked merged with the
# model's; a model trained on tracks files (kintraj_track's) has none, and says so.
if(TARGET kintraj_gesture AND TARGET kintraj_synth AND TARGET kintraj_track)
  add_test(NAME programs.kintraj_online.model_tracking
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_online> -DPROG_GESTURE=$<TARGET_FILE:kintraj_gesture>
            -DSYNTH=$<TARGET_FILE:kintraj_synth> -DTRACK=$<TARGET_FILE:kintraj_track>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_online_model_tracking
            -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_online_model_tracking_run.cmake")
  set_tests_properties(programs.kintraj_online.model_tracking PROPERTIES TIMEOUT 600 LABELS programs)
endif()
set(_ko_missing_model --model "${CMAKE_CURRENT_BINARY_DIR}/no_model.yml" --sequence "${CMAKE_CURRENT_BINARY_DIR}")
set(_ko_missing_sequence --model "${CMAKE_CURRENT_LIST_DIR}/data/tiny_rgb.png")
set(_ko_bad_every --model m.yml --sequence s --every 0)
foreach(case missing_model missing_sequence bad_every)
  string(REPLACE ";" "|" _a "${_ko_${case}}")
  add_test(NAME programs.kintraj_online.rejects_${case}
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_online> "-DARGS=${_a}" -DEXPECT_FAIL=ON
            "-DSTDERR_REGEX=^kintraj_online: " -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
  set_tests_properties(programs.kintraj_online.rejects_${case} PROPERTIES TIMEOUT 30 LABELS programs)
endforeach()
string(REPLACE ";" "|" _a "${_ko_missing_model}")
add_test(NAME programs.kintraj_online.names_the_model
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_online> "-DARGS=${_a}" -DEXPECT_FAIL=ON
          "-DSTDERR_REGEX=no_model.yml: model file not found" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
set_tests_properties(programs.kintraj_online.names_the_model PROPERTIES TIMEOUT 30 LABELS programs)

include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
set(_ko_ok --model "${CMAKE_CURRENT_LIST_DIR}/data/tiny_rgb.png" --sequence "${CMAKE_CURRENT_LIST_DIR}/data")
kintraj_cli_tests(kintraj_online
  HELP_REGEX "--every INT=10.*--window-s FLOAT=2.*--min-part-spread FLOAT=0.02.*--flow-preset TEXT:\\{fast,realtime,balanced,accurate\\}=fast.*--track-stride INT=5.*--track-length INT=15.*--min-spread FLOAT=0.03.*--static-test TEXT:\\{noise,spread\\}=noise"
  TYPO ${_ko_ok} --evry 5  TYPO_REGEX "unknown option '--evry'"
  ENUM ${_ko_ok} --flow-preset turbo  ENUM_REGEX "--flow-preset: unknown preset 'turbo' \\(expected fast, realtime, balanced or accurate\\)"
  MISSING --model "${CMAKE_CURRENT_BINARY_DIR}/no_model.yml" --sequence "${CMAKE_CURRENT_LIST_DIR}/data"
  MISSING_REGEX "--model: .*no_model.yml: model file not found")
# Integers are refused when fractional (2.5 used to run as 2), windows are positive seconds.
foreach(case every_fractional window_zero)
  if(case STREQUAL every_fractional)
    set(_a ${_ko_ok} --every 2.5)
    set(_r "^kintraj_online: --every: '2.5' is not an integer")
  else()
    set(_a ${_ko_ok} --window-s 0)
    set(_r "^kintraj_online: --window-s: must be positive, got '0'")
  endif()
  string(REPLACE ";" "|" _a "${_a}")
  add_test(NAME programs.kintraj_online.rejects_${case}
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_online> "-DARGS=${_a}" -DEXPECT_RC=2
            "-DSTDERR_REGEX=${_r}" -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
  set_tests_properties(programs.kintraj_online.rejects_${case} PROPERTIES TIMEOUT 30 LABELS programs)
endforeach()
