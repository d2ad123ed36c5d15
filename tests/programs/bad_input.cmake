# The bad-input suite of the example programs (programs/bad_inputs.cpp, docs/reliability.md):
# every program present gets one test running all its bad-input cases, each under a 30 s
# limit inside the driver; kintraj_flow also gets the atomic-output (SIGKILL) test.
add_executable(kintraj_bad_inputs ${CMAKE_CURRENT_SOURCE_DIR}/programs/bad_inputs.cpp)
target_link_libraries(kintraj_bad_inputs PRIVATE kintraj::kintraj)
foreach(_prog IN ITEMS kintraj_flow kintraj_msrc12 kintraj_track kintraj_gesture kintraj_synth)
  if(TARGET ${_prog})
    add_test(NAME programs.bad_input.${_prog}
             COMMAND kintraj_bad_inputs ${CMAKE_CURRENT_BINARY_DIR}/bad-input-${_prog} ${_prog}=$<TARGET_FILE:${_prog}>)
    set_tests_properties(programs.bad_input.${_prog} PROPERTIES TIMEOUT 600 LABELS programs)
  endif()
endforeach()
if(TARGET kintraj_flow)
  add_test(NAME programs.atomic_output.kintraj_flow
           COMMAND kintraj_bad_inputs --atomic ${CMAKE_CURRENT_BINARY_DIR}/atomic-kintraj_flow $<TARGET_FILE:kintraj_flow>)
  set_tests_properties(programs.atomic_output.kintraj_flow PROPERTIES TIMEOUT 900 LABELS programs)
endif()
