# One Catch2 executable per library area (tests/<area>/ mirrors include/kintraj/<area>/),
# sharing one CATCH_CONFIG_MAIN object library; every TEST_CASE is its own ctest test.
find_package(Catch2 2 REQUIRED)
option(KINTRAJ_UNITY_TESTS "Compile each test area's files in batches (unity build)" ON)
set(KINTRAJ_UNITY_BATCH 8 CACHE STRING "Test files per unity translation unit")
include(Catch)

add_library(kintraj_catch_main OBJECT catch_main.cpp)
target_link_libraries(kintraj_catch_main PUBLIC Catch2::Catch2 kintraj::kintraj)

set(KINTRAJ_TEST_AREAS core flow track kinematics bow learn pipeline io opencv synth testing detail reliability)
foreach(area IN LISTS KINTRAJ_TEST_AREAS)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp")
  if(NOT _srcs)
    continue()
  endif()
  add_executable(kintraj_tests_${area} ${_srcs})
  # The test files of an area are compiled a few at a time as one translation unit: the
  # OpenCV, Eigen and Catch2 headers are parsed and the solver's templates instantiated
  # once per batch instead of once per file (docs/performance.md, "Build time").
  set_target_properties(kintraj_tests_${area} PROPERTIES
    UNITY_BUILD ${KINTRAJ_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE ${KINTRAJ_UNITY_BATCH})
  target_link_libraries(kintraj_tests_${area} PRIVATE kintraj_catch_main kintraj::kintraj)
  target_include_directories(kintraj_tests_${area} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(kintraj_tests_${area} PRIVATE
    KINTRAJ_TEST_DATA_DIR="${KINTRAJ_DATA_DIR}"
    KINTRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Test cases tagged [slow] (statistics over long renderings: the same code paths as the
  # smaller tests, at a scale) get the ctest label "slow", which the `asan` test preset leaves
  # out (docs/reliability.md); `dev`, `release` and `asan-full` run them.  The files are read at
  # configure time: a tag added to an area that had none takes effect at the next configure.
  set(_has_slow FALSE)
  foreach(_src IN LISTS _srcs)
    file(STRINGS "${_src}" _slow REGEX "\\[slow\\]")
    if(_slow)
      set(_has_slow TRUE)
      break()
    endif()
  endforeach()
  if(_has_slow)
    catch_discover_tests(kintraj_tests_${area} TEST_PREFIX "${area}." TEST_SPEC "~[slow]")
    catch_discover_tests(kintraj_tests_${area} TEST_PREFIX "${area}." TEST_SPEC "[slow]"
                         PROPERTIES LABELS slow)
  else()
    catch_discover_tests(kintraj_tests_${area} TEST_PREFIX "${area}.")
  endif()
endforeach()

# Tests that run the example programs (one .cmake file per program, see programs/).
file(GLOB _program_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/programs/*.cmake")
foreach(f IN LISTS _program_tests)
  include("${f}")
endforeach()

# The module layering of include/kintraj (docs/design.md): no module includes one above it.
# The second test runs the same check on a fixture with an upward include and expects it named.
add_test(NAME layers.module_dependencies
  COMMAND ${CMAKE_COMMAND} -DKINTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
add_test(NAME layers.check_names_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DKINTRAJ_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layers/upward
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)
set_tests_properties(layers.check_names_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "include/kintraj/core/shared.hpp: core may not include flow")

# Packaging: install into a temporary prefix, move it, then use it from there with
# find_package and with pkg-config; the built programs and the docs must be installed.
find_program(KINTRAJ_PKG_CONFIG pkg-config)
mark_as_advanced(KINTRAJ_PKG_CONFIG)
# The programs of the README's table, listed here rather than taken from examples/ so that a
# program left out of the install rule fails the test; each one configured is checked if built.
set(_program_files "")
foreach(program kintraj_gesture kintraj_flow kintraj_track kintraj_synth kintraj_msrc12
                kintraj_flow_eval kintraj_online kintraj_info kintraj_capture)
  if(TARGET ${program})
    list(APPEND _program_files "$<TARGET_FILE:${program}>")
  endif()
endforeach()
list(JOIN _program_files "," _program_files)
set(_example_files "")
foreach(example quickstart_flow quickstart_gesture custom_term)
  if(TARGET ${example})
    list(APPEND _example_files "$<TARGET_FILE:${example}>")
  endif()
endforeach()
list(JOIN _example_files "," _example_files)
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DKINTRAJ_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DKINTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DKINTRAJ_VERSION=${PROJECT_VERSION}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-test
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -DPKG_CONFIG_EXECUTABLE=$<$<BOOL:${KINTRAJ_PKG_CONFIG}>:${KINTRAJ_PKG_CONFIG}>
    "-DKINTRAJ_PROGRAMS=${_program_files}"
    "-DKINTRAJ_EXAMPLES=${_example_files}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 600 LABELS package)

# The flow tests check the TUM pair's rigid reference (flow/rgbd_odometry.hpp), which needs
# OpenCV's contrib module rgbd; without it those tests are not compiled.
if(TARGET kintraj_tests_flow AND TARGET opencv_rgbd)
  target_link_libraries(kintraj_tests_flow PRIVATE opencv_rgbd)
  target_compile_definitions(kintraj_tests_flow PRIVATE KINTRAJ_HAVE_RGBD=1)
endif()

# kintraj/version.hpp equals project(kintraj VERSION ...); the second test runs the check on a
# header whose minor version drifted and expects it named.
add_test(NAME version.matches_cmake
  COMMAND ${CMAKE_COMMAND} -DKINTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/core/check_version.cmake)
add_test(NAME version.check_names_a_drift
  COMMAND ${CMAKE_COMMAND} -DKINTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/core/version_drift/version.hpp -P ${CMAKE_CURRENT_SOURCE_DIR}/core/check_version.cmake)
set_tests_properties(version.check_names_a_drift PROPERTIES
  PASS_REGULAR_EXPRESSION "version_minor is 2")

find_program(KINTRAJ_BASH bash)
mark_as_advanced(KINTRAJ_BASH)
# scripts/slurm/submit.sh's sbatch command lines (its options, the array, the dependency) with a
# fake sbatch first on PATH: no Slurm, no programs needed (issue 19).
if(KINTRAJ_BASH)
  add_test(NAME scale.slurm_submit_options
    COMMAND "${KINTRAJ_BASH}" "${CMAKE_CURRENT_SOURCE_DIR}/scale/slurm_submit_options.sh" "${PROJECT_SOURCE_DIR}")
  set_tests_properties(scale.slurm_submit_options PROPERTIES TIMEOUT 60 LABELS scale)
endif()
# Scale-out on a real engine: scripts/slurm/*.sbatch on a Slurm cluster of one node that the
# script starts on this machine (munged, slurmctld, slurmd; docs/performance.md, "Slurm").
# Skipped (77) without Debian's slurm-wlm and munge or when not root.
if(KINTRAJ_BASH AND TARGET kintraj_gesture AND TARGET kintraj_synth)
  add_test(NAME scale.slurm_localhost
    COMMAND "${KINTRAJ_BASH}" "${CMAKE_CURRENT_SOURCE_DIR}/scale/slurm_localhost.sh"
            $<TARGET_FILE:kintraj_gesture> $<TARGET_FILE:kintraj_synth> "${PROJECT_SOURCE_DIR}")
  # About 75 s in the dev build, 4 min in the ASan build (both measured at load 9).
  set_tests_properties(scale.slurm_localhost PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 LABELS scale)
endif()
