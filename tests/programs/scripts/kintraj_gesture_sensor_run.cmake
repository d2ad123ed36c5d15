# Script for programs.kintraj_gesture.sensor (run with cmake -P): sequence manifests whose
# folders lack camera.yaml (issue 18).  kintraj_gesture prints one line per distinct camera
# setup before any work, not one per video; a folder without camera.yaml and no --camera or
# --sensor is an error naming it before any descriptor; --sensor supplies the camera and
# --sensor-fps the frame rate of folders that state none (a camera.yaml's fps wins).
file(REMOVE_RECURSE "${WORK}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
# 4 videos (2 subjects x ring, push) at 160x120, 30 fps (the sensors' rate), one camera.yaml at the root.
run("${SYNTH}" --out "${WORK}/data" --subjects 2 --reps 1 --gestures ring,push --size 160x120 --seed 7)
set(manifest "${WORK}/data/manifest.csv")
file(STRINGS "${manifest}" rows)
list(POP_FRONT rows)
set(folders "")
foreach(r IN LISTS rows)
  string(REGEX MATCH "^[^,]+" f "${r}")
  list(APPEND folders "${f}")
endforeach()
list(LENGTH folders n)
if(NOT n EQUAL 4)
  message(FATAL_ERROR "expected 4 videos in the manifest, got ${n}")
endif()

# run_err(<var> <command>...): runs it (must succeed), sets <var> to its stderr.
function(run_err var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${ARGN}:\n${err}")
  set(${var} "${err}" PARENT_SCOPE)
endfunction()
# setup_lines(<var> <stderr>): how many setup lines a run printed ("N sequence(s) of WxH; ...";
# only their heads are matched, since the lines hold ';', CMake's list separator).
function(setup_lines var text)
  string(REGEX MATCHALL "kintraj_gesture: [0-9]+ sequences? of [0-9]+x[0-9]+" heads "${text}")
  list(LENGTH heads n)
  set(${var} ${n} PARENT_SCOPE)
endfunction()

# One camera.yaml for the whole dataset: one line for the 4 videos, naming the file.  (extract
# of shard 0/4 tracks one video; the setup covers the manifest.)
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x1" --shard 0/4)
setup_lines(nl "${err}")
if(NOT nl EQUAL 1 OR NOT err MATCHES "4 sequences of 160x120; camera fx [0-9.]+ fy [0-9.]+ cx [0-9.]+ cy [0-9.]+, depth [0-9.]+ units/m \\(camera\\.yaml [^)]*data/camera\\.yaml\\); 30 fps \\(camera\\.yaml\\)")
  message(FATAL_ERROR "expected one setup line naming data/camera.yaml, got ${nl}:\n${err}")
endif()

# Without the camera.yaml: an early error naming a folder, before any descriptor (no cache).
file(RENAME "${WORK}/data/camera.yaml" "${WORK}/camera.yaml.away")
string(TIMESTAMP t0 "%s%f")
execute_process(COMMAND "${PROG}" eval --dataset "${manifest}" --codebook 8 --cache "${WORK}/cache_fail"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP t1 "%s%f")
math(EXPR ms "(${t1} - ${t0}) / 1000")
message(STATUS "no camera.yaml: ${ms} ms, exit ${rc}: ${err}")
list(GET folders 0 first)
if(NOT rc EQUAL 1 OR NOT err MATCHES "^kintraj_gesture: [^\n]*${first}: no camera\\.yaml in this folder or any folder above it[^\n]*kinect-v1")
  message(FATAL_ERROR "expected exit 1 naming ${first} and the sensors, got (${rc}):\n${err}")
endif()
if(EXISTS "${WORK}/cache_fail")
  message(FATAL_ERROR "a run refused for its camera computed descriptors")
endif()
if(ms GREATER 10000)
  message(FATAL_ERROR "the camera error came after ${ms} ms, not before the work")
endif()

# --camera FILE stands for the folders' camera.yaml, frame rate included: a file stating 10 fps
# gives one setup line naming it at 10 fps (issue 18: the file's rate was dropped, "30 fps
# (assumed)"), which the default 30 fps descriptors refuse, naming the rates; with --fps 10, the
# data's rate, the folders are read at 10 fps ("given", as in kintraj_track) and accepted.
file(READ "${WORK}/camera.yaml.away" yaml)
string(REGEX REPLACE "\nfps: [^\n]*" "" yaml "${yaml}")
file(WRITE "${WORK}/given-10fps.yaml" "${yaml}fps: 10.\n")
execute_process(COMMAND "${PROG}" extract --dataset "${manifest}" --out "${WORK}/xc30" --shard 0/4 --camera "${WORK}/given-10fps.yaml"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
setup_lines(nl "${err}")
if(NOT rc EQUAL 1 OR NOT nl EQUAL 1
   OR NOT err MATCHES "4 sequences of 160x120; camera fx [^\n]*\\(camera\\.yaml [^\n]*given-10fps\\.yaml \\(given\\)\\); 10 fps \\(camera\\.yaml\\)"
   OR NOT err MATCHES "is recorded at 10 fps \\(camera\\.yaml\\) but the descriptors are computed at 30 fps")
  message(FATAL_ERROR "expected one setup line naming the given camera file at its 10 fps, refused by 30 fps descriptors (${rc}), got ${nl}:\n${err}")
endif()
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/xc" --shard 0/4 --camera "${WORK}/given-10fps.yaml" --fps 10)
setup_lines(nl "${err}")
if(NOT nl EQUAL 1 OR NOT err MATCHES "4 sequences of 160x120; camera fx [^\n]*given-10fps\\.yaml \\(given\\)\\); 10 fps \\(given\\)")
  message(FATAL_ERROR "expected one setup line of the given camera file at the given 10 fps, got ${nl}:\n${err}")
endif()

# --sensor names the camera: one line, the Kinect v1 intrinsics scaled to 160x120 (f = 525 / 4).
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x2" --shard 0/4 --sensor kinect-v1)
setup_lines(nl "${err}")
if(NOT nl EQUAL 1 OR NOT err MATCHES "4 sequences of 160x120; camera fx 131\\.25 fy 131\\.25 cx 79\\.[0-9]+ cy 59\\.[0-9]+, depth 1000 units/m \\(sensor kinect-v1\\); 30 fps \\(sensor kinect-v1\\)")
  message(FATAL_ERROR "expected one setup line of the Kinect v1 sensor, got ${nl}:\n${err}")
endif()

# A dataset recorded at another rate than the sensor's nominal one: --sensor-fps states it for
# folders without camera.yaml (the setup line says so); the default 30 fps descriptors refuse
# it, --fps 10 (the data's rate, overriding every folder's) accepts it.
execute_process(COMMAND "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x10" --shard 0/4 --sensor kinect-v1 --sensor-fps 10
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
setup_lines(nl "${err}")
if(NOT rc EQUAL 1 OR NOT nl EQUAL 1 OR NOT err MATCHES "4 sequences of 160x120; camera fx 131\\.25 [^\n]*\\(sensor kinect-v1\\); 10 fps \\(sensor fps given\\)"
   OR NOT err MATCHES "is recorded at 10 fps \\(sensor fps given\\) but the descriptors are computed at 30 fps")
  message(FATAL_ERROR "expected one setup line at the sensor fps given, refused by 30 fps descriptors (${rc}), got ${nl}:\n${err}")
endif()
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x10b" --shard 0/4 --sensor kinect-v1 --fps 10)
setup_lines(nl "${err}")
if(NOT nl EQUAL 1 OR NOT err MATCHES "4 sequences of 160x120; camera fx 131\\.25 [^\n]*\\(sensor kinect-v1\\); 10 fps \\(given\\)")
  message(FATAL_ERROR "expected one setup line at the given 10 fps, got ${nl}:\n${err}")
endif()

# One folder with its own camera.yaml, the others the sensor's: one line per setup (1 + 3).
list(GET folders 2 third)
file(RENAME "${WORK}/camera.yaml.away" "${WORK}/data/${third}/camera.yaml")
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x3" --shard 0/4 --sensor kinect-v1)
setup_lines(nl "${err}")
if(NOT nl EQUAL 2 OR NOT err MATCHES "3 sequences of 160x120;[^\n]*\\(sensor kinect-v1\\)" OR NOT err MATCHES "1 sequence of 160x120;[^\n]*\\(camera\\.yaml [^\n]*${third}/camera\\.yaml\\)")
  message(FATAL_ERROR "expected two setup lines (3 of the sensor, 1 of ${third}/camera.yaml), got ${nl}:\n${err}")
endif()
# The folder's own camera.yaml fps wins over --sensor-fps, and its setup line says so (shard 2/4
# tracks that folder alone, at its 30 fps).
run_err(err "${PROG}" extract --dataset "${manifest}" --out "${WORK}/x4" --shard 2/4 --sensor kinect-v1 --sensor-fps 10)
setup_lines(nl "${err}")
if(NOT nl EQUAL 2 OR NOT err MATCHES "3 sequences of 160x120;[^\n]*\\(sensor kinect-v1\\); 10 fps \\(sensor fps given\\)"
   OR NOT err MATCHES "1 sequence of 160x120;[^\n]*${third}/camera\\.yaml\\); 30 fps \\(camera\\.yaml, not the sensor fps given \\(10\\)\\)")
  message(FATAL_ERROR "expected the camera.yaml's fps to win over --sensor-fps, and said, got ${nl}:\n${err}")
endif()

# predict --sequence takes --sensor too and prints the sequence's setup.
list(GET folders 1 second)
run("${PROG}" train --dataset "${manifest}" --codebook 8 --sensor kinect-v1 --model "${WORK}/model.yml")
run_err(err "${PROG}" predict --model "${WORK}/model.yml" --sequence "${WORK}/data/${second}" --sensor kinect-v1)
if(NOT err MATCHES "${second}: [0-9]+ frames of 160x120; camera fx 131\\.25 [^\n]*\\(sensor kinect-v1\\)")
  message(FATAL_ERROR "predict --sequence --sensor printed no sensor setup line:\n${err}")
endif()
if(NOT err MATCHES "kintraj_gesture: tracking: from model [^\n]*model\\.yml\n" OR NOT err MATCHES "; tracking: flow preset fast, track stride 5 px")
  message(FATAL_ERROR "predict --sequence does not say it tracks with the model's settings:\n${err}")
endif()
# A tracker option given to predict overrides the model's tracking section, and is named.
run_err(err "${PROG}" predict --model "${WORK}/model.yml" --sequence "${WORK}/data/${second}" --sensor kinect-v1 --track-stride 6)
if(NOT err MATCHES "tracking: from model [^\n]*model\\.yml; --track-stride given: 6\n" OR NOT err MATCHES "; tracking: flow preset fast, track stride 6 px")
  message(FATAL_ERROR "predict --sequence --track-stride 6 does not override the model's tracking:\n${err}")
endif()
