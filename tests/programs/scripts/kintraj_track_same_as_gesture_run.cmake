# Script for programs.kintraj_track.same_as_gesture (run with cmake -P): one tracker
# configuration (issue 18).  On small rendered videos, the tracks kintraj_track writes, given
# to `kintraj_gesture predict --tracks`, give the same prediction and the same per-class
# scores as `predict --sequence` on the same video, with the defaults and with the same
# non-default tracker options on both programs.
file(REMOVE_RECURSE "${WORK}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
# 4 videos (2 subjects x ring, push) at 160x120 and 10 fps: a few dozen frames each.
run("${SYNTH}" --out "${WORK}/data" --subjects 2 --reps 1 --gestures ring,push --size 160x120 --fps 10 --seed 5)
file(READ "${WORK}/data/manifest.csv" manifest)
string(REGEX MATCH "\n([^,\n]+),[^,\n]+,ring" _ "${manifest}")
set(video "${WORK}/data/${CMAKE_MATCH_1}")
if(NOT IS_DIRECTORY "${video}")
  message(FATAL_ERROR "no ring video in the manifest:\n${manifest}")
endif()

# tracker options (as one string, ';'-separated) and a name per case
set(case_default "")
set(case_options "--track-stride;4;--static-test;spread;--min-spread;0.02;--track-length;10")
foreach(case default options)
  set(opts ${case_${case}})
  run("${PROG}" train --dataset "${WORK}/data/manifest.csv" --fps 10 --codebook 8 ${opts} --model "${WORK}/${case}.yml")
  run("${PROG}" predict --model "${WORK}/${case}.yml" --fps 10 --sequence "${video}")
  set(from_sequence "${OUT}")
  run("${TRACK}" --sequence "${video}" ${opts} --out "${WORK}/${case}.csv")
  run("${PROG}" predict --model "${WORK}/${case}.yml" --fps 10 --tracks "${WORK}/${case}.csv")
  set(from_tracks "${OUT}")
  message(STATUS "${case}: predict --sequence:\n${from_sequence}predict --tracks:\n${from_tracks}")
  if(NOT from_sequence MATCHES "^(ring|push)\n  ")
    message(FATAL_ERROR "${case}: predict --sequence printed no prediction:\n${from_sequence}")
  endif()
  if(NOT from_sequence STREQUAL from_tracks)
    message(FATAL_ERROR "${case}: kintraj_track + predict --tracks differs from predict --sequence:\n"
                        "--sequence:\n${from_sequence}--tracks:\n${from_tracks}")
  endif()
  file(STRINGS "${WORK}/${case}.csv" rows)
  list(LENGTH rows n_rows)
  if(n_rows LESS 20)
    message(FATAL_ERROR "${case}: kintraj_track wrote only ${n_rows} rows")
  endif()
endforeach()
# The two settings really track differently (else the second case would prove nothing).
file(SHA256 "${WORK}/default.csv" a)
file(SHA256 "${WORK}/options.csv" b)
if(a STREQUAL b)
  message(FATAL_ERROR "the tracker options changed nothing in kintraj_track's output")
endif()
