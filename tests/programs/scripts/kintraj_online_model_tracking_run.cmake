# Script for programs.kintraj_online.model_tracking (run with cmake -P): kintraj_online tracks
# with the settings in the model's tracking section (how kintraj_gesture train tracked its
# videos), says so in one line and prints them in the setup line; a tracker option given on
# the command line overrides the model's and is named, the merged settings are what is checked
# (--region-noise on alone over a static-camera model; --seed-test off over it); a model trained on tracks files has no
# tracking section and both programs say so (issue 18).
file(REMOVE_RECURSE "${WORK}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
run("${SYNTH}" --out "${WORK}/data" --subjects 2 --reps 1 --gestures ring,push --size 160x120 --fps 10 --seed 5)
file(READ "${WORK}/data/manifest.csv" manifest)
string(REGEX MATCH "\n([^,\n]+),[^,\n]+,ring" _ "${manifest}")
set(video "${WORK}/data/${CMAKE_MATCH_1}")
# Non-default tracking: a 4-pixel grid and the absolute static test at 2 cm.
run("${PROG_GESTURE}" train --dataset "${WORK}/data/manifest.csv" --fps 10 --codebook 8
    --track-stride 4 --static-test spread --min-spread 0.02 --model "${WORK}/model.yml")

# online(<var> <csv> [options...]): kintraj_online on the ring video (MODEL: model.yml unless set).
function(online var csv)
  if(NOT MODEL)
    set(MODEL "${WORK}/model.yml")
  endif()
  execute_process(COMMAND "${PROG}" --model "${MODEL}" --sequence "${video}" --every 5 --min-parts 1 --out "${csv}" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 240)
  message(STATUS "kintraj_online ${ARGN}: exit ${rc}\n${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kintraj_online ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  set(${var} "${err}" PARENT_SCOPE)
endfunction()

# The model's settings, and no override named.
online(err "${WORK}/model.csv")
if(NOT err MATCHES "kintraj_online: tracking: from model [^\n]*model\\.yml\n")
  message(FATAL_ERROR "no 'tracking: from model' line (or overrides named without options):\n${err}")
endif()
if(NOT err MATCHES "fps \\([^\n]*; tracking: flow preset fast, track stride 4 px, track length 15 frames, static test spread \\(min spread 0\\.02 m\\), static camera off, max width 320 px\n")
  message(FATAL_ERROR "the setup line does not show the model's tracking:\n${err}")
endif()

# Explicit options override the model's, one by one, and are named; the rest stay the model's.
online(err "${WORK}/override.csv" --flow-preset realtime --track-stride 6)
if(NOT err MATCHES "tracking: from model [^\n]*model\\.yml; --flow-preset given: realtime; --track-stride given: 6\n")
  message(FATAL_ERROR "the overrides are not named:\n${err}")
endif()
if(NOT err MATCHES "; tracking: flow preset realtime, track stride 6 px, track length 15 frames, static test spread \\(min spread 0\\.02 m\\)")
  message(FATAL_ERROR "the setup line does not show the overridden tracking:\n${err}")
endif()

# The model's tracking is really used: the library defaults given explicitly track differently
# (other parts counts in the decisions).
online(err "${WORK}/defaults.csv" --track-stride 5 --static-test noise)
if(NOT err MATCHES "; tracking: flow preset fast, track stride 5 px, track length 15 frames, static test noise")
  message(FATAL_ERROR "the setup line does not show the defaults given:\n${err}")
endif()
file(READ "${WORK}/model.csv" a)
file(READ "${WORK}/defaults.csv" b)
if(a STREQUAL b)
  message(FATAL_ERROR "the model's tracking and the library default gave the same decisions:\n${a}")
endif()

# The options are checked merged with the model's section: over a model tracked with the static
# camera, --region-noise on alone is valid (kintraj_online and predict --sequence alike).
run("${PROG_GESTURE}" train --dataset "${WORK}/data/manifest.csv" --fps 10 --codebook 8 --static-camera on
    --model "${WORK}/static.yml")
set(MODEL "${WORK}/static.yml")
online(err "${WORK}/static.csv" --region-noise on)
if(NOT err MATCHES "tracking: from model [^\n]*static\\.yml; --region-noise given: on\n" OR NOT err MATCHES "static camera on \\(region noise on, seed test on\\), max width 320 px\n")
  message(FATAL_ERROR "kintraj_online --region-noise on over a static-camera model:\n${err}")
endif()
execute_process(COMMAND "${PROG_GESTURE}" predict --model "${WORK}/static.yml" --fps 10 --sequence "${video}" --region-noise on
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "predict --sequence --region-noise on over a static-camera model: exit ${rc}\n${err}")
if(NOT rc EQUAL 0 OR NOT err MATCHES "tracking: from model [^\n]*static\\.yml; --region-noise given: on\n"
   OR NOT err MATCHES "static camera on \\(region noise on, seed test on\\), max width 320 px\n")
  message(FATAL_ERROR "predict --sequence --region-noise on over a static-camera model (${rc}):\n${out}\n${err}")
endif()
# --max-width 0 over the same model: the frames at their own size, named and shown.
online(err "${WORK}/static_fullsize.csv" --max-width 0)
if(NOT err MATCHES "tracking: from model [^\n]*static\\.yml; --max-width given: 0\n" OR NOT err MATCHES "seed test on\\), max width off\n")
  message(FATAL_ERROR "kintraj_online --max-width 0 over a static-camera model:\n${err}")
endif()
# --seed-test off over the same model: the model's static camera without the seed-pixel test.
online(err "${WORK}/static_noseed.csv" --seed-test off)
if(NOT err MATCHES "tracking: from model [^\n]*static\\.yml; --seed-test given: off\n" OR NOT err MATCHES "static camera on \\(seed test off\\), max width 320 px\n")
  message(FATAL_ERROR "kintraj_online --seed-test off over a static-camera model:\n${err}")
endif()
# Over a model without the static camera it is still a usage error (exit 2), in both programs.
foreach(program online gesture)
  if(program STREQUAL online)
    set(cmd "${PROG}")
  else()
    set(cmd "${PROG_GESTURE}" predict)
  endif()
  execute_process(COMMAND ${cmd} --model "${WORK}/model.yml" --sequence "${video}" --region-noise on
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "--region-noise on needs --static-camera on")
    message(FATAL_ERROR "${cmd} --region-noise on over a model without the static camera (${rc}):\n${err}")
  endif()
endforeach()

# A model trained on tracks files (made by kintraj_track here, with non-default settings the
# model cannot know) has no tracking section: kintraj_online and predict --sequence say so and
# track with the library default.
string(REGEX MATCH "\n([^,\n]+),[^,\n]+,push" _ "${manifest}")
set(push "${WORK}/data/${CMAKE_MATCH_1}")
set(tracks_manifest "tracks,subject,gesture\n")
foreach(v ring push)
  set(dir "${video}")
  if(v STREQUAL push)
    set(dir "${push}")
  endif()
  run("${TRACK}" --sequence "${dir}" --track-stride 4 --out "${WORK}/${v}.csv")
  string(APPEND tracks_manifest "${v}.csv,s,${v}\n")
endforeach()
file(WRITE "${WORK}/tracks.csv" "${tracks_manifest}")
run("${PROG_GESTURE}" train --dataset "${WORK}/tracks.csv" --fps 10 --codebook 4 --model "${WORK}/from_tracks.yml")
file(STRINGS "${WORK}/from_tracks.yml" tracking_keys REGEX "^tracking:")
if(tracking_keys)
  message(FATAL_ERROR "a model trained on tracks files has a tracking section: ${tracking_keys}")
endif()
set(MODEL "${WORK}/from_tracks.yml")
online(err "${WORK}/from_tracks.csv")
if(NOT err MATCHES "kintraj_online: tracking: the library default \\([^\n]*from_tracks\\.yml has no tracking section\\)\n"
   OR NOT err MATCHES "; tracking: flow preset fast, track stride 5 px")
  message(FATAL_ERROR "kintraj_online on a model trained on tracks files:\n${err}")
endif()
execute_process(COMMAND "${PROG_GESTURE}" predict --model "${WORK}/from_tracks.yml" --fps 10 --sequence "${video}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "predict --sequence on a model trained on tracks files: exit ${rc}\n${err}")
if(NOT rc EQUAL 0 OR NOT err MATCHES "kintraj_gesture: tracking: the library default \\([^\n]*from_tracks\\.yml has no tracking section\\)\n")
  message(FATAL_ERROR "predict --sequence on a model trained on tracks files (${rc}):\n${out}\n${err}")
endif()
