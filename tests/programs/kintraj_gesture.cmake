# End-to-end runs of kintraj_gesture on a synthetic tracks dataset, and bad-input runs.
if(NOT TARGET kintraj_gesture)
  return()
endif()
add_executable(make_synthetic_gestures "${CMAKE_CURRENT_LIST_DIR}/make_synthetic_gestures.cpp")
target_link_libraries(make_synthetic_gestures PRIVATE kintraj::kintraj)
set(_kg_dir "${CMAKE_CURRENT_BINARY_DIR}/kintraj_gesture_test")
add_test(NAME programs.kintraj_gesture.end_to_end
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> -DMAKE_DATA=$<TARGET_FILE:make_synthetic_gestures>
          -DWORK=${_kg_dir} -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_gesture_run.cmake")
set_tests_properties(programs.kintraj_gesture.end_to_end PROPERTIES TIMEOUT 300 LABELS programs)

# The command line (examples/common/cli.hpp): the program, each subcommand's own --help, a typo,
# a bad enum value, a missing file, all before any work.
include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
set(_kg_manifest "${CMAKE_CURRENT_LIST_DIR}/data/tiny_rgb.png")  # an existing file: the checks come before it is read
kintraj_cli_tests(kintraj_gesture
  HELP_REGEX "Subcommands:.*eval.*train.*predict.*demo"
  TYPO eval --dataset ${_kg_manifest} --codebok 8  TYPO_REGEX "unknown option '--codebok'"
  ENUM eval --dataset ${_kg_manifest} --kernel poly  ENUM_REGEX "--kernel: unknown kernel 'poly' \\(expected chi2, rbf or linear\\)"
  MISSING eval --dataset ${CMAKE_CURRENT_BINARY_DIR}/no_such_manifest.csv  MISSING_REGEX "--dataset: .*no_such_manifest.csv: file not found"
  FAST_SECONDS 30)
kintraj_cli_tests(kintraj_gesture SUBCOMMAND demo
  HELP_REGEX "--track-stride INT=5.*--track-length INT=15.*--min-spread FLOAT=0.03.*--window-frames"
  TYPO demo --subject 2  TYPO_REGEX "unknown option '--subject'"
  ENUM demo --static-test absolute  ENUM_REGEX "--static-test: 'absolute' is not one of \\{noise,spread\\}"
  FAST_SECONDS 30)
kintraj_cli_tests(kintraj_gesture SUBCOMMAND predict
  HELP_REGEX "--model TEXT REQUIRED.*--tracks TEXT.*--sequence TEXT"
  TYPO predict --model ${_kg_manifest} --track ${_kg_manifest}  TYPO_REGEX "unknown option '--track'"
  ENUM predict --model ${_kg_manifest} --tracks ${_kg_manifest} --flow-preset slow
  ENUM_REGEX "--flow-preset: unknown preset 'slow' \\(expected fast, realtime, balanced or accurate\\)"
  MISSING predict --model ${CMAKE_CURRENT_BINARY_DIR}/no_model.yml --tracks ${_kg_manifest}
  MISSING_REGEX "--model: .*no_model.yml: model file not found")
