# quickstart_flow: runs on Teddy when the shared data exists.
if(TARGET quickstart_flow AND EXISTS "${KINTRAJ_DATA_DIR}/middlebury-teddy/rgb1.png")
  add_test(NAME programs.quickstart_flow.teddy
           COMMAND quickstart_flow "${KINTRAJ_DATA_DIR}/middlebury-teddy")
  # Teddy's true scene flow is (-0.1, 0, 0) m per frame at every pixel.
  set_tests_properties(programs.quickstart_flow.teddy PROPERTIES TIMEOUT 120 LABELS programs
                       PASS_REGULAR_EXPRESSION "= \\(-0\\.(09|10|11)[0-9]*, -?0\\.00[0-9]*, -?0\\.0[0-9]*\\) m/frame")
endif()
