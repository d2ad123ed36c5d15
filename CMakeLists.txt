cmake_minimum_required(VERSION 3.25)
project(kintraj VERSION 0.1.0
        DESCRIPTION "Dense 3D+t motion trajectories and kinematic gesture recognition for RGB-D video"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(KINTRAJ_BUILD_TESTS "Build unit tests" ${PROJECT_IS_TOP_LEVEL})
option(KINTRAJ_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(KINTRAJ_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" OFF)
option(KINTRAJ_BUILD_FUZZERS "Build the libFuzzer harnesses of the readers (clang only)" OFF)
# OFF by default (a C++ user needs no Python); ON in the dev preset.  ON makes a missing
# Python 3 / numpy / pybind11 an error that names the Debian packages (python/CMakeLists.txt).
option(KINTRAJ_BUILD_PYTHON "Build the kintraj Python module (pybind11, numpy)" OFF)
set(KINTRAJ_WITH_OPENNI2 "AUTO" CACHE STRING "Build the OpenNI2 capture adapter: ON, OFF or AUTO")
set_property(CACHE KINTRAJ_WITH_OPENNI2 PROPERTY STRINGS ON OFF AUTO)

if(EXISTS "${PROJECT_SOURCE_DIR}/../shared/data")
  get_filename_component(_kintraj_default_data "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
else()
  set(_kintraj_default_data "")
endif()
set(KINTRAJ_DATA_DIR "${_kintraj_default_data}" CACHE PATH
    "Folder with the shared public RGB-D data (tests and benchmarks skip what is missing)")

find_package(Eigen3 REQUIRED NO_MODULE)
if(Eigen3_VERSION VERSION_LESS 3.4)
  message(FATAL_ERROR "kintraj needs Eigen 3.4 or newer, found ${Eigen3_VERSION}")
endif()
# The OpenCV modules the headers use; cmake/install.cmake finds the same list in the package config.
set(KINTRAJ_OPENCV_COMPONENTS core imgproc imgcodecs features2d ml video)
find_package(OpenCV 4 REQUIRED COMPONENTS ${KINTRAJ_OPENCV_COMPONENTS})
find_package(OpenMP COMPONENTS CXX)

file(GLOB_RECURSE KINTRAJ_HEADERS CONFIGURE_DEPENDS
     RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/include/kintraj/*.hpp")
# The OpenNI2 adapter is verified only where OpenNI2 is found (see examples/).
list(FILTER KINTRAJ_HEADERS EXCLUDE REGEX "openni2")
file(GLOB_RECURSE KINTRAJ_OPTIONAL_HEADERS CONFIGURE_DEPENDS
     RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/include/kintraj/*openni2*.hpp")
# flow/rgbd_odometry.hpp needs OpenCV's contrib module rgbd (the TUM reference flow): verified
# only where it is found, installed always.
if(NOT TARGET opencv_rgbd)
  list(FILTER KINTRAJ_HEADERS EXCLUDE REGEX "rgbd_odometry")
  list(APPEND KINTRAJ_OPTIONAL_HEADERS include/kintraj/flow/rgbd_odometry.hpp)
endif()

add_library(kintraj INTERFACE)
add_library(kintraj::kintraj ALIAS kintraj)
target_compile_features(kintraj INTERFACE cxx_std_20)
target_sources(kintraj INTERFACE
  FILE_SET HEADERS BASE_DIRS include FILES ${KINTRAJ_HEADERS}
  FILE_SET optional_headers TYPE HEADERS BASE_DIRS include FILES ${KINTRAJ_OPTIONAL_HEADERS})
# Imported targets only: OpenCV's opencv_<module> targets carry their own include folder
# (as SYSTEM, being imported), so no absolute path is written into the exported target.
list(TRANSFORM KINTRAJ_OPENCV_COMPONENTS PREPEND opencv_ OUTPUT_VARIABLE _kintraj_opencv_targets)
target_link_libraries(kintraj INTERFACE Eigen3::Eigen ${_kintraj_opencv_targets})
if(OpenMP_CXX_FOUND)
  target_link_libraries(kintraj INTERFACE OpenMP::OpenMP_CXX)
endif()
set_target_properties(kintraj PROPERTIES VERIFY_INTERFACE_HEADER_SETS ${PROJECT_IS_TOP_LEVEL}
                                         INTERFACE_HEADER_SETS_TO_VERIFY HEADERS)

include(cmake/install.cmake)

if(KINTRAJ_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KINTRAJ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KINTRAJ_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(KINTRAJ_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(KINTRAJ_BUILD_TESTS OR KINTRAJ_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
