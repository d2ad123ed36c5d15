# Script for programs.kintraj_gesture.extract (cmake -P): extraction as its own step (issue 19).
# PROG = kintraj_gesture, MAKE_DATA = make_synthetic_gestures, WORK, SOURCE_DIR, PYTHON (may be empty).
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${MAKE_DATA}" "${WORK}/data" 3 3 RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "make_synthetic_gestures failed")
endif()
set(manifest "${WORK}/data/manifest.csv")

function(run expect_rc)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    message(FATAL_ERROR "${ARGN}: exit ${rc}, expected ${expect_rc}:\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
  set(ERR "${err}" PARENT_SCOPE)
endfunction()
# The files of an extraction folder and their hashes, as one sorted text.  A writer killed by
# SIGKILL may leave its hidden temporary (.<name>.kintraj-tmp-<hex>, which every reader skips):
# not part of the result.
function(folder_digest dir out_var)
  file(GLOB files RELATIVE "${dir}" "${dir}/*")
  list(FILTER files EXCLUDE REGEX "\\.kintraj-tmp-")
  list(SORT files)
  set(text "")
  foreach(f IN LISTS files)
    file(SHA256 "${dir}/${f}" h)
    string(APPEND text "${f} ${h}\n")
  endforeach()
  set(${out_var} "${text}" PARENT_SCOPE)
endfunction()

# One process: every video, exit 0, the index complete (36 videos + header).
run(0 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/one" --jobs 2)
if(NOT OUT MATCHES "shard 0/1: 36 videos: 36 extracted, 0 reused, 0 failed; index written")
  message(FATAL_ERROR "unexpected summary: ${OUT}")
endif()
file(STRINGS "${WORK}/one/index.csv" index)
list(LENGTH index n)
if(NOT n EQUAL 37)
  message(FATAL_ERROR "index.csv has ${n} lines, expected 37")
endif()
folder_digest("${WORK}/one" one)

# Three shards at once (execute_process runs its COMMANDs concurrently, as a pipeline; each
# writes its summary to /dev/null, so none can be killed by a closed pipe).
set(shard_cmd "exec \"$0\" extract --dataset \"$1\" --out \"$2\" --shard \"$3\" --jobs \"$4\" > /dev/null")
execute_process(
  COMMAND sh -c "${shard_cmd}" "${PROG}" "${manifest}" "${WORK}/three" 0/3 1
  COMMAND sh -c "${shard_cmd}" "${PROG}" "${manifest}" "${WORK}/three" 1/3 1
  COMMAND sh -c "${shard_cmd}" "${PROG}" "${manifest}" "${WORK}/three" 2/3 2
  RESULTS_VARIABLE rcs OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rcs STREQUAL "0;0;0")
  message(FATAL_ERROR "concurrent shards exited ${rcs}: ${err}")
endif()
# The last shards may have finished together: a re-run of any shard completes the index.
run(0 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/three" --shard 1/3)
if(NOT OUT MATCHES "12 videos: 0 extracted, 12 reused, 0 failed; index written")
  message(FATAL_ERROR "the re-run redid work: ${OUT}")
endif()
folder_digest("${WORK}/three" three)
if(NOT one STREQUAL three)
  message(FATAL_ERROR "three concurrent shards differ from one process:\n${one}\nvs\n${three}")
endif()

# An engine's run (`what`, the command after --) into DIR: exit 0, stdout matching `expect`,
# and the same bytes as one process.
function(engine_run what dir expect)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "KINTRAJ_GESTURE=${PROG}" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${expect}")
    message(FATAL_ERROR "${what} (${rc}): ${out}\n${err}")
  endif()
  folder_digest("${dir}" got)
  if(NOT one STREQUAL got)
    message(FATAL_ERROR "${what}: the shards differ from one process")
  endif()
endfunction()

# GNU parallel over 4 shards (scripts/extract-parallel.sh), when parallel is installed.
find_program(PARALLEL parallel)
if(PARALLEL)
  engine_run("GNU parallel" "${WORK}/par" "extracted 36 videos"
             bash "${SOURCE_DIR}/scripts/extract-parallel.sh" "${manifest}" "${WORK}/par" 4 1 -- -j 2)
else()
  message(STATUS "GNU parallel not installed: extract-parallel.sh not run")
endif()

# Dask (examples/python/dask_extract.py): a LocalCluster of 2 worker processes, one task per
# shard, when python3 has dask.distributed (Debian python3-distributed).
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" -c "import distributed" RESULT_VARIABLE no_dask OUTPUT_QUIET ERROR_QUIET)
  if(no_dask EQUAL 0)
    engine_run("Dask" "${WORK}/dask" "shard 5/6: exit 0"
               "${PYTHON}" "${SOURCE_DIR}/examples/python/dask_extract.py" "${manifest}" "${WORK}/dask" --workers 2 --shards 6)
  else()
    message(STATUS "python3 has no dask.distributed: dask_extract.py not run")
  endif()
endif()

# The Slurm array script's shard arithmetic: tasks 1-3 of an array that starts at 1.
foreach(task 1 2 3)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "KINTRAJ_GESTURE=${PROG}" SLURM_ARRAY_TASK_ID=${task} SLURM_ARRAY_TASK_MIN=1
                          SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1
                          bash "${SOURCE_DIR}/scripts/slurm/extract.sbatch" "${manifest}" "${WORK}/slurm"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  math(EXPR shard "${task} - 1")
  if(NOT rc EQUAL 0 OR NOT out MATCHES "shard ${shard}/3: 12 videos")
    message(FATAL_ERROR "extract.sbatch as task ${task} (${rc}): ${out}\n${err}")
  endif()
endforeach()
run(0 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/slurm" --shard 0/3)
folder_digest("${WORK}/slurm" slurm)
if(NOT one STREQUAL slurm)
  message(FATAL_ERROR "the Slurm array's shards differ from one process")
endif()
# A step (--array=0-4:2: task 4 is the third shard), a resubmitted task (--array=1 with
# KINTRAJ_SHARDS=3: its index is the shard), and a list that is not a range (refused).
foreach(case "4;0;2;3;-;2/3" "1;1;1;1;3;1/3" "9;0;1;3;-;-")  # id;min;step;count;KINTRAJ_SHARDS;shard
  list(GET case 0 id)
  list(GET case 1 min)
  list(GET case 2 step)
  list(GET case 3 count)
  list(GET case 4 shards)
  list(GET case 5 expect)
  string(REPLACE "-" "" shards "${shards}")
  string(REPLACE "-" "" expect "${expect}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "KINTRAJ_GESTURE=${PROG}" SLURM_ARRAY_TASK_ID=${id} SLURM_ARRAY_TASK_MIN=${min}
                          SLURM_ARRAY_TASK_STEP=${step} SLURM_ARRAY_TASK_COUNT=${count} "KINTRAJ_SHARDS=${shards}"
                          bash "${SOURCE_DIR}/scripts/slurm/extract.sbatch" "${manifest}" "${WORK}/slurm"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect AND (NOT rc EQUAL 0 OR NOT out MATCHES "shard ${expect}: 12 videos: 0 extracted, 12 reused"))
    message(FATAL_ERROR "extract.sbatch as task ${id} of ${min}-...:${step} (${rc}): ${out}\n${err}")
  elseif(NOT expect AND (NOT rc EQUAL 2 OR NOT err MATCHES "array task 9 is not one of 3 shards"))
    message(FATAL_ERROR "extract.sbatch accepted task 9 of 3 (${rc}): ${out}\n${err}")
  endif()
endforeach()
# eval.sbatch as the dependent job runs it (scale.slurm_localhost runs both under a real Slurm).
execute_process(COMMAND ${CMAKE_COMMAND} -E env "KINTRAJ_GESTURE=${PROG}"
                        bash "${SOURCE_DIR}/scripts/slurm/eval.sbatch" "${WORK}/slurm" "${WORK}/rep_slurm" --codebook 16 --C 1,100
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK}/rep_slurm/report.json")
  message(FATAL_ERROR "eval.sbatch (${rc}): ${out}\n${err}")
endif()

# A killed extraction (SIGKILL at some point) resumes to the same bytes.
find_program(TIMEOUT timeout)
if(TIMEOUT)
  execute_process(COMMAND "${TIMEOUT}" -s KILL 0.4 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/killed" --jobs 1
                  OUTPUT_QUIET ERROR_QUIET)
  run(0 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/killed")
  folder_digest("${WORK}/killed" killed)
  if(NOT one STREQUAL killed)
    message(FATAL_ERROR "a killed and resumed extraction differs from one process")
  endif()
endif()

# eval on the folder reads no frames and gives the accuracy eval on the manifest gives.
run(0 "${PROG}" eval --extracted "${WORK}/one" --codebook 16 --C 1,100 --report "${WORK}/rep_x")
run(0 "${PROG}" eval --dataset "${manifest}" --codebook 16 --C 1,100 --report "${WORK}/rep_m" --jobs 1)
file(READ "${WORK}/rep_x/report.json" jx)
file(READ "${WORK}/rep_m/report.json" jm)
string(JSON ax GET "${jx}" accuracy)
string(JSON am GET "${jm}" accuracy)
if(NOT ax STREQUAL am)
  message(FATAL_ERROR "eval --extracted gave accuracy ${ax}, eval --dataset ${am}")
endif()
run(0 "${PROG}" train --extracted "${WORK}/one" --codebook 16 --C 10 --model "${WORK}/m.yml")
# predict every video of the folder with that model: a line per video, then the accuracy.
run(0 "${PROG}" predict --model "${WORK}/m.yml" --extracted "${WORK}/one")
string(REGEX MATCHALL "\n" lines "${OUT}")
list(LENGTH lines n_lines)
if(NOT OUT MATCHES "^video,gesture,predicted\ntracks/p0_circle0.csv,circle," OR NOT n_lines EQUAL 37
   OR NOT ERR MATCHES "of 36 videos predicted as their gesture")
  message(FATAL_ERROR "predict --extracted: ${OUT}\n${ERR}")
endif()

# Bad input: a shard out of range (usage, exit 2); other settings (named); a bad video in the
# middle (recorded as failed, the rest go on, exit 1), then mended (the re-run completes).
run(2 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/one" --shard 3/3)
if(NOT ERR MATCHES "--shard: shard '3/3': needs 0 <= I < N")
  message(FATAL_ERROR "bad shard message: ${ERR}")
endif()
run(1 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/one" --fps 10)
if(NOT ERR MATCHES "settings.txt: the folder was extracted with other settings: fps: 30 there, 10 now")
  message(FATAL_ERROR "settings mismatch message: ${ERR}")
endif()
run(1 "${PROG}" eval --extracted "${WORK}/one" --fps 10)
file(READ "${WORK}/data/tracks/p1_swipe1.csv" good)
file(WRITE "${WORK}/data/tracks/p1_swipe1.csv" "track_id,frame,x,y,z,u,v\n0,0,1,2\n")
run(1 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/bad")
if(NOT OUT MATCHES "36 videos: 35 extracted, 0 reused, 1 failed; index written" OR NOT ERR MATCHES "p1_swipe1.csv: failed: .*line 2")
  message(FATAL_ERROR "a bad video: ${OUT}\n${ERR}")
endif()
file(STRINGS "${WORK}/bad/index.csv" bad_rows REGEX ",failed,")
list(LENGTH bad_rows nbad)
if(NOT nbad EQUAL 1)
  message(FATAL_ERROR "expected one failed row, got ${nbad}")
endif()
run(0 "${PROG}" eval --extracted "${WORK}/bad" --codebook 16 --C 1,100)
if(NOT OUT MATCHES "1 video failed and was left out")
  message(FATAL_ERROR "eval --extracted does not report the failed video: ${OUT}")
endif()
file(WRITE "${WORK}/data/tracks/p1_swipe1.csv" "${good}")
run(0 "${PROG}" extract --dataset "${manifest}" --out "${WORK}/bad")
if(NOT OUT MATCHES "1 extracted, 35 reused, 0 failed")
  message(FATAL_ERROR "the mended video was not the only one redone: ${OUT}")
endif()

# The 10-line numpy loader of docs/formats.md reads the folder (python3 with numpy only).
if(PYTHON)
  file(READ "${SOURCE_DIR}/docs/formats.md" doc)
  string(FIND "${doc}" "Reading it from Python needs numpy only:" at)
  string(SUBSTRING "${doc}" ${at} -1 doc)
  string(REGEX MATCH "```python\n(.*)\n```" _ "${doc}")
  string(REGEX REPLACE "\n```.*" "" loader "${CMAKE_MATCH_1}")
  file(WRITE "${WORK}/loader.py" "${loader}\n"
       "X, y, groups = load_extracted(r'${WORK}/one')\n"
       "assert len(X) == 36 and len(set(y)) == 4 and len(set(groups)) == 3, (len(X), set(y), set(groups))\n"
       "assert all(a.ndim == 2 and a.shape[1] == 1 + 8 + 15 for a in X)  # channel, kin, tshape (the dense preset)\n"
       "assert sum(a.shape[0] for a in X) > 36\n"
       "print('numpy loader ok', len(X))\n")
  run(0 "${PYTHON}" "${WORK}/loader.py")
  if(NOT OUT MATCHES "numpy loader ok 36")
    message(FATAL_ERROR "the numpy loader: ${OUT}")
  endif()
endif()
