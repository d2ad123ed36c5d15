# Runs kintraj_track on a two-frame folder sequence made of the Teddy pair, with its exact scene
# flow and with the built-in solver, then checks the CSV, the figure and the video, and that bad
# input fails with a one-line message.
# Exits with 77 (skipped) when the shared data is absent.
set(teddy "${DATA_DIR}/middlebury-teddy")
if(NOT EXISTS "${teddy}/gt_scene_flow.pfm")
  message("SKIPPED: shared data middlebury-teddy not found")
  cmake_language(EXIT 77)
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
set(seq "${WORK_DIR}/seq")
file(MAKE_DIRECTORY "${seq}/rgb" "${seq}/depth" "${WORK_DIR}/flows")
file(COPY_FILE "${teddy}/rgb1.png" "${seq}/rgb/0.png")
file(COPY_FILE "${teddy}/rgb2.png" "${seq}/rgb/1.png")
file(COPY_FILE "${teddy}/depth1.png" "${seq}/depth/0.png")
file(COPY_FILE "${teddy}/depth2.png" "${seq}/depth/1.png")
file(COPY_FILE "${teddy}/gt_scene_flow.pfm" "${WORK_DIR}/flows/0.pfm")

function(expect_failure what pattern)
  execute_process(COMMAND "${PROGRAM}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${what}: expected a failure, got exit 0")
  endif()
  if(NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: stderr does not match '${pattern}': ${err}")
  endif()
  string(REGEX MATCHALL "\n" lines "${err}")
  list(LENGTH lines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "${what}: expected a one-line message, got: ${err}")
  endif()
endfunction()

execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${teddy}/camera.yaml" --flows "${WORK_DIR}/flows"
          --out "${WORK_DIR}/tracks.csv" --track-length 1 --visualize "${WORK_DIR}/tracks.png" --video "${WORK_DIR}/tracks.avi"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kintraj_track failed (${rc}): ${err}")
endif()
# stderr is not a terminal: one line saying the camera, units and frame rate in use, then
# progress as plain lines (never a bar redrawn with carriage returns), ending with 2/2.
# Teddy's camera.yaml states no frame rate, and the line says so.
if(NOT err MATCHES "^kintraj_track: [^\n]*seq: 2 frames of 450x375; camera fx 450 fy 450 cx 224.5 cy 187, depth 1000 units/m \\(camera\\.yaml [^\n]*middlebury-teddy/camera\\.yaml \\(given\\)\\); 30 fps \\(assumed: camera\\.yaml has no fps\\)\n"
   OR NOT err MATCHES "2/2 frames, elapsed [0-9]+:[0-9][0-9]" OR err MATCHES "\r")
  message(FATAL_ERROR "stderr is not a terminal: expected the setup line and plain progress lines, got: ${err}")
endif()

# A camera file given with --camera is read as the folder's own camera.yaml would be, frame rate
# included (issue 18: it was "30 fps (assumed)"); --fps still overrides it.
file(WRITE "${WORK_DIR}/given-25fps.yaml" "%YAML:1.0\n---\nfx: 450.\nfy: 450.\ncx: 224.5\ncy: 187.\ndepth_scale: 1000.\nfps: 25.\n")
execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${WORK_DIR}/given-25fps.yaml" --flows "${WORK_DIR}/flows"
          --out "${WORK_DIR}/given.csv" --track-length 1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "depth 1000 units/m \\(camera\\.yaml [^\n]*given-25fps\\.yaml \\(given\\)\\); 25 fps \\(camera\\.yaml\\)\n")
  message(FATAL_ERROR "kintraj_track --camera with fps 25 (${rc}): expected the file's 25 fps and its source, got: ${err}")
endif()
execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${WORK_DIR}/given-25fps.yaml" --fps 12 --flows "${WORK_DIR}/flows"
          --out "${WORK_DIR}/given.csv" --track-length 1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "\\(given\\)\\); 12 fps \\(given\\)\n")
  message(FATAL_ERROR "kintraj_track --camera with fps 25 --fps 12 (${rc}): expected --fps to win, got: ${err}")
endif()

file(STRINGS "${WORK_DIR}/tracks.csv" rows)
list(GET rows 0 header)
if(NOT header STREQUAL "track_id,frame,x,y,z,u,v")
  message(FATAL_ERROR "bad CSV header: ${header}")
endif()
list(LENGTH rows n)
# Teddy's 450x375 is tracked as 225x188 (--max-width 320): 1,692 cells of the 5-pixel grid.
if(n LESS 1001)
  message(FATAL_ERROR "expected at least 500 two-point tracks, got ${n} rows")
endif()
# The first 200 tracks: two rows each, one id, frames 0 then 1 (the numbers themselves are
# checked by the unit tests of the tracker and of the CSV writer).
foreach(i RANGE 1 400 2)
  math(EXPR j "${i} + 1")
  list(GET rows ${i} a)
  list(GET rows ${j} b)
  string(REPLACE "," ";" a "${a}")
  string(REPLACE "," ";" b "${b}")
  list(LENGTH a fields)
  list(GET a 0 id_a)
  list(GET b 0 id_b)
  list(GET a 1 f_a)
  list(GET b 1 f_b)
  if(NOT fields EQUAL 7 OR NOT id_a STREQUAL id_b OR NOT f_a EQUAL 0 OR NOT f_b EQUAL 1)
    message(FATAL_ERROR "rows ${i}, ${j} are not one track over frames 0 and 1")
  endif()
endforeach()
foreach(f tracks.png tracks.avi)
  file(SIZE "${WORK_DIR}/${f}" size)
  if(size LESS 1000)
    message(FATAL_ERROR "${f} is too small (${size} bytes)")
  endif()
endforeach()

# The same pair through the built-in solver (realtime preset) instead of the exact flow.
execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${teddy}/camera.yaml" --flow-preset realtime
          --out "${WORK_DIR}/solved.csv" --track-length 1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "kintraj_track with the solver failed (${rc}): ${err}")
endif()
file(STRINGS "${WORK_DIR}/solved.csv" solved)
list(LENGTH solved n_solved)
if(n_solved LESS 201)
  message(FATAL_ERROR "expected at least 100 tracks from the solved flow, got ${n_solved} rows")
endif()

expect_failure("missing sequence" "nowhere.*not found" --sequence "${WORK_DIR}/nowhere" --out "${WORK_DIR}/x.csv" --flows "${WORK_DIR}/flows")
expect_failure("bad stride" "--track-stride: 'zero' is not an integer" --sequence "${seq}" --out "${WORK_DIR}/x.csv" --track-stride zero)
expect_failure("fractional length" "--track-length: '2.5' is not an integer" --sequence "${seq}" --out "${WORK_DIR}/x.csv" --track-length 2.5)
expect_failure("bad preset" "--flow-preset: unknown preset 'fastest'" --sequence "${seq}" --out "${WORK_DIR}/x.csv" --flow-preset fastest)
expect_failure("unknown option" "unknown option '--frobnicate'" --sequence "${seq}" --out "${WORK_DIR}/x.csv" --frobnicate 1)
file(MAKE_DIRECTORY "${WORK_DIR}/noflows")
expect_failure("too few flows" "noflows.*need 1 .pfm flows, found 0" --sequence "${seq}" --camera "${teddy}/camera.yaml"
               --out "${WORK_DIR}/x.csv" --flows "${WORK_DIR}/noflows")
# No camera.yaml in the sequence folder or above it, and none given: the depth units are
# unknown, so the run is refused naming the folder (issue 18: no silent Kinect defaults).
expect_failure("no camera" "no camera.yaml in this folder or any folder above it" --sequence "${seq}" --out "${WORK_DIR}/x.csv"
               --flows "${WORK_DIR}/flows")
if(EXISTS "${WORK_DIR}/x.csv")
  message(FATAL_ERROR "a failed run left an output file")
endif()

# Safe outputs (issue 20): "--out -" streams the CSV to stdout (the summary line goes to
# stderr); an output naming an input frame is refused before the work; an image cannot stream.
execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${teddy}/camera.yaml" --flows "${WORK_DIR}/flows" --out - --track-length 1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^track_id,frame,x,y,z,u,v\n[0-9]+,0," OR NOT err MATCHES "trajectories written to -")
  message(FATAL_ERROR "--out - (${rc}): stdout does not start with the CSV or the summary is not on stderr: ${err}")
endif()
if(EXISTS "${WORK_DIR}/-" OR EXISTS "${CMAKE_CURRENT_BINARY_DIR}/-")
  message(FATAL_ERROR "--out - wrote a file named '-'")
endif()
# A sequence shorter than the track length gives no track, and says why (issue 18).
execute_process(
  COMMAND "${PROGRAM}" --sequence "${seq}" --camera "${teddy}/camera.yaml" --flows "${WORK_DIR}/flows" --out "${WORK_DIR}/short.csv"
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "has 2 frames, but accepted tracks are 15 steps long.*need 16 frames: no track can be accepted")
  message(FATAL_ERROR "a 2-frame sequence with the default track length (${rc}) did not warn: ${err}")
endif()
file(SHA256 "${seq}/rgb/0.png" before)
expect_failure("output is an input" "0.png: is the same file as the input" --sequence "${seq}" --camera "${teddy}/camera.yaml"
               --flows "${WORK_DIR}/flows"
               --out "${seq}/rgb/0.png")
file(SHA256 "${seq}/rgb/0.png" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "the input frame was changed")
endif()
expect_failure("image to stdout" "-: standard output is not available" --sequence "${seq}" --camera "${teddy}/camera.yaml"
               --flows "${WORK_DIR}/flows"
               --out "${WORK_DIR}/x.csv" --visualize -)

# Cameras and units (issue 18): a folder without camera.yaml needs a camera or a named sensor;
# the sensor's intrinsics only fit frames of its aspect ratio (Teddy is 450x375).
expect_failure("sensor for another aspect" "450x375 are not a scaled 640x480 image" --sequence "${seq}" --sensor kinect-v1
               --out "${WORK_DIR}/x.csv" --flows "${WORK_DIR}/flows")
expect_failure("unknown sensor" "--sensor: unknown sensor 'kinect'" --sequence "${seq}" --sensor kinect --out "${WORK_DIR}/x.csv")
# Real TUM frames (depth in 1/5000 m) in the folder layout: named as TUM they read at their true
# depth (the desk at about 1-2 m), and the line that says what was used names the sensor.
# (Tracked as 320x240 by default, --max-width: an 8-pixel grid there is 16 pixels of the input.)
set(tum "${DATA_DIR}/tum-fr2-desk-pair")
if(EXISTS "${tum}/rgb1.png")
  set(tseq "${WORK_DIR}/tum")
  file(MAKE_DIRECTORY "${tseq}/rgb" "${tseq}/depth")
  file(COPY_FILE "${tum}/rgb1.png" "${tseq}/rgb/0.png")
  file(COPY_FILE "${tum}/rgb2.png" "${tseq}/rgb/1.png")
  file(COPY_FILE "${tum}/depth1.png" "${tseq}/depth/0.png")
  file(COPY_FILE "${tum}/depth2.png" "${tseq}/depth/1.png")
  expect_failure("TUM frames without a camera" "no camera.yaml in this folder or any folder above it" --sequence "${tseq}"
                 --out "${WORK_DIR}/x.csv")
  execute_process(
    COMMAND "${PROGRAM}" --sequence "${tseq}" --sensor tum --fps 30 --flow-preset fast --track-length 1 --track-stride 8
            --out "${WORK_DIR}/tum.csv"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "640x480; camera fx 525 fy 525 cx 319.5 cy 239.5, depth 5000 units/m \\(sensor tum\\); 30 fps \\(given\\)")
    message(FATAL_ERROR "kintraj_track --sensor tum (${rc}): ${err}")
  endif()
  # Their frame rate: --sensor-fps states it for a folder that states none (no camera.yaml).
  execute_process(
    COMMAND "${PROGRAM}" --sequence "${tseq}" --sensor tum --sensor-fps 10 --flow-preset fast --track-length 1 --track-stride 16
            --out "${WORK_DIR}/tum10.csv"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT err MATCHES "depth 5000 units/m \\(sensor tum\\); 10 fps \\(sensor fps given\\)")
    message(FATAL_ERROR "kintraj_track --sensor tum --sensor-fps 10 (${rc}): ${err}")
  endif()
  file(STRINGS "${WORK_DIR}/tum.csv" rows)
  list(LENGTH rows n_rows)
  if(n_rows LESS 101)
    message(FATAL_ERROR "expected at least 50 tracks on the TUM pair, got ${n_rows} rows")
  endif()
  # Median depth of the tracked points: the desk scene, not 5 times too far.
  set(z "")
  foreach(r IN LISTS rows)
    if(r MATCHES "^[0-9]+,0,[^,]+,[^,]+,([^,]+),")
      list(APPEND z "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  list(SORT z COMPARE NATURAL)
  list(LENGTH z nz)
  math(EXPR mid "${nz} / 2")
  list(GET z ${mid} zmed)
  if(zmed LESS 0.5 OR zmed GREATER 3.5)
    message(FATAL_ERROR "median depth of the TUM tracks is ${zmed} m, expected the desk at 0.5-3.5 m")
  endif()
  # --max-width: the 640x480 frames are tracked as 320x240 by default and at their own size with
  # 0; the CSV's pixels are the input's either way (columns beyond 320 in both), and the grid
  # stride applies to the tracked frames (about four times the tracks at full size).
  function(u_max_and_tracks csv out_u out_n)
    file(STRINGS "${csv}" rows)
    set(umax 0)
    set(n 0)
    foreach(r IN LISTS rows)
      if(r MATCHES "^[0-9]+,0,[^,]+,[^,]+,[^,]+,([0-9]+)")
        math(EXPR n "${n} + 1")
        if(CMAKE_MATCH_1 GREATER umax)
          set(umax ${CMAKE_MATCH_1})
        endif()
      endif()
    endforeach()
    set(${out_u} ${umax} PARENT_SCOPE)
    set(${out_n} ${n} PARENT_SCOPE)
  endfunction()
  execute_process(
    COMMAND "${PROGRAM}" --sequence "${tseq}" --sensor tum --fps 30 --flow-preset fast --track-length 1 --track-stride 8
            --max-width 0 --out "${WORK_DIR}/tum_full.csv"
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "kintraj_track --max-width 0 (${rc}): ${err}")
  endif()
  u_max_and_tracks("${WORK_DIR}/tum.csv" u_shrunk n_shrunk)
  u_max_and_tracks("${WORK_DIR}/tum_full.csv" u_full n_full)
  message(STATUS "TUM pair: ${n_shrunk} tracks up to u ${u_shrunk} at 320x240, ${n_full} up to u ${u_full} at 640x480")
  if(u_shrunk LESS 500 OR u_full LESS 500)
    message(FATAL_ERROR "the tracks' pixels are not in the input's 640x480 (largest u ${u_shrunk} shrunk, ${u_full} at full size)")
  endif()
  math(EXPR n_expected "3 * ${n_shrunk}")
  if(n_full LESS n_expected)
    message(FATAL_ERROR "the stride did not apply to the tracked size: ${n_full} tracks at 640x480, ${n_shrunk} at 320x240")
  endif()
endif()
expect_failure("max width too small" "max_width must be 0 \\(no limit\\) or at least 32" --sequence "${seq}" --camera "${teddy}/camera.yaml"
               --out "${WORK_DIR}/x.csv" --max-width 8)
