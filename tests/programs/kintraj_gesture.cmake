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

kintraj_cli_tests(kintraj_gesture SUBCOMMAND extract
  HELP_REGEX "--dataset TEXT REQUIRED.*--out TEXT REQUIRED.*--shard TEXT:I/N=0/1.*--jobs"
  TYPO extract --dataset ${_kg_manifest} --out ${CMAKE_CURRENT_BINARY_DIR}/x --shrd 0/1  TYPO_REGEX "unknown option '--shrd'"
  ENUM extract --dataset ${_kg_manifest} --out ${CMAKE_CURRENT_BINARY_DIR}/x --flow-preset slow
  ENUM_REGEX "--flow-preset: unknown preset 'slow' \\(expected fast, realtime, balanced or accurate\\)"
  MISSING extract --dataset ${CMAKE_CURRENT_BINARY_DIR}/no_such_manifest.csv --out ${CMAKE_CURRENT_BINARY_DIR}/x
  MISSING_REGEX "--dataset: .*no_such_manifest.csv: file not found"
  FAST_SECONDS 30)  # a hang guard, as for the others: wall time under load says nothing about the work done

# The integers inside text options (--window-frames L:STRIDE, demo's --size WxH) are checked as
# the integer options are (cli::decimal_integer): the exponent form is refused, not read as 10.
add_test(NAME programs.kintraj_gesture.cli.window_exponent
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> "-DARGS=eval|--dataset|${_kg_manifest}|--window-frames|30:1e1"
          -DEXPECT_RC=2 "-DSTDERR_REGEX=^kintraj_gesture: --window-frames: STRIDE: '1e1' is not an integer in \\[1, 1000000\\]"
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
add_test(NAME programs.kintraj_gesture.cli.demo_size_exponent
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> "-DARGS=demo|--size|1e1x30" -DEXPECT_RC=2
          "-DSTDERR_REGEX=^kintraj_gesture: --size: W: '1e1' is not an integer in \\[1, 100000\\]"
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/run_expect.cmake")
set_tests_properties(programs.kintraj_gesture.cli.window_exponent programs.kintraj_gesture.cli.demo_size_exponent
                     PROPERTIES TIMEOUT 30 LABELS programs)

# Extraction as its own step: one process, three concurrent shards, GNU parallel, the Slurm
# array script, a SIGKILL and resume (all byte for byte), eval/train on the folder, bad input,
# and the numpy loader of docs/formats.md.
find_program(KINTRAJ_PYTHON_FOR_TESTS NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_kg_py "")
if(KINTRAJ_PYTHON_FOR_TESTS)
  execute_process(COMMAND "${KINTRAJ_PYTHON_FOR_TESTS}" -c "import numpy" RESULT_VARIABLE _np OUTPUT_QUIET ERROR_QUIET)
  if(_np EQUAL 0)
    set(_kg_py "${KINTRAJ_PYTHON_FOR_TESTS}")
  endif()
endif()
add_test(NAME programs.kintraj_gesture.extract
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> -DMAKE_DATA=$<TARGET_FILE:make_synthetic_gestures>
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_gesture_extract -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPYTHON=${_kg_py}
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_gesture_extract_run.cmake")
set_tests_properties(programs.kintraj_gesture.extract PROPERTIES TIMEOUT 400 LABELS programs)
