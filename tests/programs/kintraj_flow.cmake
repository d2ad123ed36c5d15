# kintraj_flow: a run on Teddy (when the shared data exists) and bad-input runs.
if(TARGET kintraj_flow)
  set(_kf_dir "${CMAKE_CURRENT_BINARY_DIR}/kintraj_flow")
  file(MAKE_DIRECTORY "${_kf_dir}")
  set(_kf_data "${CMAKE_CURRENT_SOURCE_DIR}/programs/data")
  set(_kf_run "${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/run_expect.cmake")
  set(_teddy "${KINTRAJ_DATA_DIR}/middlebury-teddy")

  function(kintraj_flow_test name)
    cmake_parse_arguments(T "FAIL" "REGEX;STDOUT" "ARGS;FILES" ${ARGN})
    string(REPLACE ";" "|" _a "${T_ARGS}")
    string(REPLACE ";" "|" _f "${T_FILES}")
    add_test(NAME programs.kintraj_flow.${name}
      COMMAND ${CMAKE_COMMAND} "-DPROG=$<TARGET_FILE:kintraj_flow>" "-DARGS=${_a}" "-DFILES=${_f}"
              "-DEXPECT_FAIL=${T_FAIL}" "-DSTDERR_REGEX=${T_REGEX}" "-DSTDOUT_REGEX=${T_STDOUT}" -P "${_kf_run}")
    set_tests_properties(programs.kintraj_flow.${name} PROPERTIES TIMEOUT 120 LABELS programs)
  endfunction()

  set(_tiny --rgb1 ${_kf_data}/tiny_rgb.png --rgb2 ${_kf_data}/tiny_rgb.png --intrinsics 40,40,15.5,11.5)
  kintraj_flow_test(tiny_pair_runs ARGS ${_tiny} --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png
                    --out ${_kf_dir}/tiny.pfm --optical-flow ${_kf_dir}/tiny.flo --visualize ${_kf_dir}/tiny.png --timing
                    FILES ${_kf_dir}/tiny.pfm ${_kf_dir}/tiny.flo ${_kf_dir}/tiny.png STDOUT "pyramid .* ms, matching .* solve .* output")
  kintraj_flow_test(all_depth_missing FAIL REGEX "tiny_depth_all_missing.png: no valid depth"
                    ARGS ${_tiny} --depth1 ${_kf_data}/tiny_depth_all_missing.png --depth2 ${_kf_data}/tiny_depth.png
                    --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(eight_bit_depth FAIL REGEX "tiny_depth_8bit.png: depth must be 16-bit"
                    ARGS ${_tiny} --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth_8bit.png
                    --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(unreadable_file FAIL REGEX "no_such_file.png: file not found"
                    ARGS ${_tiny} --depth1 ${_kf_data}/no_such_file.png --depth2 ${_kf_data}/tiny_depth.png
                    --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(bad_intrinsics FAIL REGEX "--intrinsics: .*focal lengths must be finite and > 0"
                    ARGS --rgb1 ${_kf_data}/tiny_rgb.png --rgb2 ${_kf_data}/tiny_rgb.png --intrinsics 0,40,15.5,11.5
                    --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(unparseable_intrinsics FAIL REGEX "--intrinsics: expected fx,fy,cx,cy"
                    ARGS ${_tiny} --intrinsics 40,40 --depth1 ${_kf_data}/tiny_depth.png
                    --depth2 ${_kf_data}/tiny_depth.png --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(bad_preset FAIL REGEX "--flow-preset: unknown preset 'fastest'"
                    ARGS ${_tiny} --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png
                    --flow-preset fastest --out ${_kf_dir}/bad.pfm)
  # The command line (examples/common/cli.hpp): help, version, a typo, a bad preset, a missing
  # file; and the values that used to run: a negative focal length, a misspelt --visualize.
  include("${CMAKE_CURRENT_SOURCE_DIR}/programs/scripts/cli_tests.cmake")
  set(_tiny_pair ${_tiny} --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png --out ${_kf_dir}/bad.pfm)
  kintraj_cli_tests(kintraj_flow
    HELP_REGEX "--flow-preset TEXT:\\{fast,realtime,balanced,accurate\\}=balanced"
    TYPO ${_tiny_pair} --visualise ${_kf_dir}/typo.png  TYPO_REGEX "unknown option '--visualise'"
    ENUM ${_tiny_pair} --flow-preset=fastest  ENUM_REGEX "--flow-preset: unknown preset 'fastest' \\(expected fast, realtime, balanced or accurate\\)"
    MISSING --rgb1 ${_kf_data}/no_such.png --depth1 ${_kf_data}/tiny_depth.png --rgb2 ${_kf_data}/tiny_rgb.png
            --depth2 ${_kf_data}/tiny_depth.png --intrinsics 40,40,15.5,11.5 --out ${_kf_dir}/bad.pfm
    MISSING_REGEX "--rgb1: .*no_such.png: file not found")
  kintraj_flow_test(negative_focal_length FAIL REGEX "^kintraj_flow: --intrinsics: .*focal lengths must be finite and > 0"
                    ARGS --rgb1 ${_kf_data}/tiny_rgb.png --rgb2 ${_kf_data}/tiny_rgb.png --intrinsics -1,450,224,187
                    --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png --out ${_kf_dir}/bad.pfm)
  kintraj_flow_test(deprecated_preset_warns REGEX "^kintraj_flow: warning: --preset is deprecated, use --flow-preset\n$" ARGS ${_tiny} --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png
                    --preset fast --out ${_kf_dir}/deprecated.pfm FILES ${_kf_dir}/deprecated.pfm)
  # Safe outputs (issue 20, docs/reliability.md): '-' streams the PFM, an image cannot stream,
  # an output naming an input (a copy of the test image) is refused before the work.
  configure_file(${_kf_data}/tiny_rgb.png ${_kf_dir}/input_rgb.png COPYONLY)
  set(_tiny_depths --depth1 ${_kf_data}/tiny_depth.png --depth2 ${_kf_data}/tiny_depth.png)
  kintraj_flow_test(out_dash ARGS ${_tiny} ${_tiny_depths} --out - STDOUT "^PF\n[0-9]+ [0-9]+\n-1\n")
  kintraj_flow_test(visualize_dash FAIL REGEX "^kintraj_flow: -: standard output is not available"
                    ARGS ${_tiny} ${_tiny_depths} --out ${_kf_dir}/bad.pfm --visualize -)
  kintraj_flow_test(two_outputs_dash FAIL REGEX "-: is the same file as the output '-'"
                    ARGS ${_tiny} ${_tiny_depths} --out - --optical-flow -)
  kintraj_flow_test(occlusion_mask_dash FAIL REGEX "^kintraj_flow: -: standard output is not available"
                    ARGS ${_tiny} ${_tiny_depths} --out ${_kf_dir}/bad.pfm --occlusion-mask -)
  kintraj_flow_test(occlusion_fill_tiny ARGS ${_tiny} ${_tiny_depths} --out ${_kf_dir}/tiny_filled.pfm --occlusion-fill
                    --occlusion-mask ${_kf_dir}/tiny_mask.png --timing FILES ${_kf_dir}/tiny_filled.pfm ${_kf_dir}/tiny_mask.png
                    STDOUT "all solves, check and fill .* ms")
  kintraj_flow_test(out_is_input FAIL REGEX "input_rgb.png: is the same file as the input"
                    ARGS --rgb1 ${_kf_dir}/input_rgb.png --rgb2 ${_kf_data}/tiny_rgb.png --intrinsics 40,40,15.5,11.5
                    ${_tiny_depths} --out ${_kf_dir}/input_rgb.png)
  if(EXISTS "${_teddy}/rgb1.png")
    kintraj_flow_test(teddy ARGS --rgb1 ${_teddy}/rgb1.png --depth1 ${_teddy}/depth1.png --rgb2 ${_teddy}/rgb2.png
                      --depth2 ${_teddy}/depth2.png --camera ${_teddy}/camera.yaml --out ${_kf_dir}/teddy.pfm
                      --optical-flow ${_kf_dir}/teddy.flo --visualize ${_kf_dir}/teddy.png
                      FILES ${_kf_dir}/teddy.pfm ${_kf_dir}/teddy.flo ${_kf_dir}/teddy.png)
    if(EXISTS "${KINTRAJ_DATA_DIR}/tum-fr2-desk-pair/rgb1.png")
      set(_tum "${KINTRAJ_DATA_DIR}/tum-fr2-desk-pair")
      kintraj_flow_test(sizes_differ FAIL REGEX "rgb1.png: is 640x480 but .*rgb1.png is 450x375"
                        ARGS --rgb1 ${_teddy}/rgb1.png --depth1 ${_teddy}/depth1.png --rgb2 ${_tum}/rgb1.png
                        --depth2 ${_tum}/depth1.png --camera ${_teddy}/camera.yaml --out ${_kf_dir}/bad.pfm)
    endif()
  endif()
endif()
