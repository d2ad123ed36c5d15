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
