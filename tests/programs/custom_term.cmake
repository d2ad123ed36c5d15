# custom_term: a user-defined gradient-constancy term added to the energy; on Teddy when the
# shared data exists, else on the rendered plane the program makes itself.
if(TARGET custom_term)
  add_test(NAME programs.custom_term.runs COMMAND custom_term "${KINTRAJ_DATA_DIR}/middlebury-teddy")
  set_tests_properties(programs.custom_term.runs PROPERTIES TIMEOUT 180 LABELS programs
                       PASS_REGULAR_EXPRESSION "default \\+ gradient constancy: +EPE3D [0-9]\\.[0-9]+ mm")
  add_test(NAME programs.custom_term.rendered_plane COMMAND custom_term "${CMAKE_CURRENT_BINARY_DIR}/no-such-dir")
  set_tests_properties(programs.custom_term.rendered_plane PROPERTIES TIMEOUT 120 LABELS programs
                       PASS_REGULAR_EXPRESSION "rendered plane.*default \\+ gradient constancy: +EPE3D 0\\.[0-9]+ mm")
endif()
