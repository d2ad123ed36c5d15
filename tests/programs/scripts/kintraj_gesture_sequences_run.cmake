# Script for programs.kintraj_gesture.sequence_manifest (run with cmake -P).
file(REMOVE_RECURSE "${WORK}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
run("${SYNTH}" --out "${WORK}/data" --subjects 2 --reps 2 --gestures ring,push --size 160x120 --seed 3)
string(TIMESTAMP _t0 "%s%f")
run("${PROG}" eval --dataset "${WORK}/data/manifest.csv" --codebook 16 --static-camera on
    --report "${WORK}/report" --cache "${WORK}/cache")
string(TIMESTAMP _t1 "%s%f")
math(EXPR _max_ms "(${_t1} - ${_t0}) / 3000")
message(STATUS "eval: ${_max_ms} ms x 3")
# Everything is validated before any work (issue 18): on this sequence manifest, whose scene
# flow takes seconds, a bad enum value fails at parse time and a protocol the data cannot
# serve fails after reading the manifest, before any descriptor: each failing run must take
# less than a third of the wall time of the real eval (timed first, so the bound holds on a
# loaded machine too; on an idle one the failures take about 0.3 s).
function(fails_fast max_ms rc_expected expect)
  string(TIMESTAMP t0 "%s%f")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s%f")
  math(EXPR ms "(${t1} - ${t0}) / 1000")
  message(STATUS "${ms} ms, exit ${rc}: ${err}")
  if(NOT rc EQUAL rc_expected OR NOT err MATCHES "${expect}")
    message(FATAL_ERROR "expected exit ${rc_expected} and '${expect}', got (${rc}): ${err}")
  endif()
  if(ms GREATER max_ms)
    message(FATAL_ERROR "took ${ms} ms, more than ${max_ms} ms (a third of the real eval): ${ARGN}")
  endif()
endfunction()
fails_fast(${_max_ms} 2 "--kernel: unknown kernel 'poly' \\(expected chi2, rbf or linear\\)"
           "${PROG}" eval --dataset "${WORK}/data/manifest.csv" --static-camera on --kernel poly --cache "${WORK}/cache_fail")
fails_fast(${_max_ms} 2 "--protocol: unknown protocol 'lopo'" "${PROG}" eval --dataset "${WORK}/data/manifest.csv" --protocol lopo)
fails_fast(${_max_ms} 1 "subject 'nobody' is not in the dataset"
           "${PROG}" eval --dataset "${WORK}/data/manifest.csv" --protocol subjects:nobody --cache "${WORK}/cache_fail")
if(EXISTS "${WORK}/cache_fail")
  message(FATAL_ERROR "a run that failed its checks computed descriptors")
endif()
file(READ "${WORK}/report/report.json" json)
string(JSON n GET "${json}" n_videos)
if(NOT n EQUAL 8)
  message(FATAL_ERROR "expected 8 videos, got ${n}")
endif()
# A second run takes the trajectories from the cache.
run("${PROG}" eval --dataset "${WORK}/data/manifest.csv" --codebook 16 --static-camera on --cache "${WORK}/cache")
run("${PROG}" train --dataset "${WORK}/data/manifest.csv" --codebook 16 --static-camera on --model "${WORK}/model.yml")
file(READ "${WORK}/data/manifest.csv" manifest)
string(REGEX MATCH "\n([^,\n]+),[^,\n]+,push" _ "${manifest}")
run("${PROG}" predict --model "${WORK}/model.yml" --sequence "${WORK}/data/${CMAKE_MATCH_1}")
if(NOT OUT MATCHES "^push\n")
  message(FATAL_ERROR "a training video of 'push' was predicted as:\n${OUT}")
endif()
