# The README's quickstart builds, runs, and recognises the held-out helix.
if(TARGET quickstart_gesture)
  add_test(NAME programs.quickstart_gesture COMMAND $<TARGET_FILE:quickstart_gesture>)
  set_tests_properties(programs.quickstart_gesture PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "predicted helix" LABELS programs)
endif()
