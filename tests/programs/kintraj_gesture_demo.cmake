# The main job, small: kintraj_gesture demo on 2 subjects x 3 gestures x 2 repetitions at
# 160x120 (a few hundred frames), checking the report, the figures and the bad-argument path.
if(NOT TARGET kintraj_gesture)
  return()
endif()
add_test(NAME programs.kintraj_gesture.demo_small
  COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_gesture_demo
          -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_gesture_demo_run.cmake")
set_tests_properties(programs.kintraj_gesture.demo_small PROPERTIES TIMEOUT 600 LABELS programs)

# Sequence manifests: kintraj_synth writes RGB-D folders, kintraj_gesture runs scene flow and
# the tracker on them (eval, train, predict --sequence).
if(TARGET kintraj_synth)
  add_test(NAME programs.kintraj_gesture.sequence_manifest
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> -DSYNTH=$<TARGET_FILE:kintraj_synth>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_gesture_sequences
            -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_gesture_sequences_run.cmake")
  set_tests_properties(programs.kintraj_gesture.sequence_manifest PROPERTIES TIMEOUT 600 LABELS programs)
endif()

# Sequence folders without camera.yaml: --sensor, one setup line per camera setup, and an early
# error naming a folder whose camera is unknown.
if(TARGET kintraj_synth)
  add_test(NAME programs.kintraj_gesture.sensor
    COMMAND ${CMAKE_COMMAND} -DPROG=$<TARGET_FILE:kintraj_gesture> -DSYNTH=$<TARGET_FILE:kintraj_synth>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/kintraj_gesture_sensor
            -P "${CMAKE_CURRENT_LIST_DIR}/scripts/kintraj_gesture_sensor_run.cmake")
  set_tests_properties(programs.kintraj_gesture.sensor PROPERTIES TIMEOUT 600 LABELS programs)
endif()
