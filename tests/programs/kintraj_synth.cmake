# kintraj_synth end to end: a tiny dataset (1 subject, 1 repetition, 2 gestures,
# 64x48) is written, then read back by the hidden Catch test of tests/synth/dataset.cpp.
if(TARGET kintraj_synth AND TARGET kintraj_tests_synth)
  set(_synth_out "${CMAKE_CURRENT_BINARY_DIR}/programs/kintraj_synth_out")
  add_test(NAME programs.kintraj_synth.clean COMMAND ${CMAKE_COMMAND} -E rm -rf "${_synth_out}")
  add_test(NAME programs.kintraj_synth.writes_dataset
    COMMAND $<TARGET_FILE:kintraj_synth> --out "${_synth_out}" --subjects 1 --reps 1 --gestures ring,push
            --size 64x48 --seed 3 --ground-truth)
  add_test(NAME programs.kintraj_synth.output_reads_back
    COMMAND $<TARGET_FILE:kintraj_tests_synth> "kintraj_synth output reads back")
  set_tests_properties(programs.kintraj_synth.clean PROPERTIES FIXTURES_SETUP kintraj_synth_clean)
  set_tests_properties(programs.kintraj_synth.writes_dataset PROPERTIES
    FIXTURES_REQUIRED kintraj_synth_clean FIXTURES_SETUP kintraj_synth_out TIMEOUT 120)
  set_tests_properties(programs.kintraj_synth.output_reads_back PROPERTIES
    FIXTURES_REQUIRED kintraj_synth_out ENVIRONMENT "KINTRAJ_SYNTH_OUTPUT=${_synth_out}" TIMEOUT 60)

  # Bad arguments: non-zero exit with a one-line message.
  set(_bad_subjects --out "${_synth_out}_bad" --subjects 0)
  set(_bad_gesture --out "${_synth_out}_bad" --gestures ring,wave)
  set(_bad_size --out "${_synth_out}_bad" --size 100x100)
  set(_bad_number --out "${_synth_out}_bad" --difficulty abc)
  set(_bad_flag --out "${_synth_out}_bad" --colour red)
  set(_bad_missing_out --subjects 2)
  set(_bad_missing_value --out)
  foreach(case subjects gesture size number flag missing_out missing_value)
    add_test(NAME programs.kintraj_synth.rejects_${case} COMMAND $<TARGET_FILE:kintraj_synth> ${_bad_${case}})
    set_tests_properties(programs.kintraj_synth.rejects_${case} PROPERTIES WILL_FAIL TRUE TIMEOUT 30)
  endforeach()
  add_test(NAME programs.kintraj_synth.names_the_problem
    COMMAND $<TARGET_FILE:kintraj_synth> --out "${_synth_out}_bad" --gestures wave)
  set_tests_properties(programs.kintraj_synth.names_the_problem PROPERTIES
    PASS_REGULAR_EXPRESSION "^kintraj_synth: --gestures: unknown gesture 'wave'" TIMEOUT 30)
endif()
# The command line (examples/common/cli.hpp).  kintraj_synth reads no input, so it has no
# missing-path case.
include("${CMAKE_CURRENT_LIST_DIR}/scripts/cli_tests.cmake")
kintraj_cli_tests(kintraj_synth
  HELP_REGEX "--subjects INT=5.*--size TEXT:WxH=320x240.*--fps FLOAT=30"
  TYPO --out ${CMAKE_CURRENT_BINARY_DIR}/programs/kintraj_synth_typo --subject 2  TYPO_REGEX "unknown option '--subject'"
  ENUM --out ${CMAKE_CURRENT_BINARY_DIR}/programs/kintraj_synth_enum --gestures ring,wave
  ENUM_REGEX "--gestures: unknown gesture 'wave' \\(known: ring, triangle, flexion, rotation, push\\)")
