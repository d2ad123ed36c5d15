# Every examples/<name>.cpp is one program <name>.  Programs whose name contains
# "openni2" or "capture" are built only with the OpenNI2 adapter (KINTRAJ_WITH_OPENNI2).
file(GLOB _examples CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

set(KINTRAJ_HAVE_OPENNI2 OFF)
if(NOT KINTRAJ_WITH_OPENNI2 STREQUAL "OFF")
  find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
  find_library(OPENNI2_LIBRARY OpenNI2)
  if(OPENNI2_INCLUDE_DIR AND OPENNI2_LIBRARY)
    set(KINTRAJ_HAVE_OPENNI2 ON)
  elseif(KINTRAJ_WITH_OPENNI2 STREQUAL "ON")
    message(FATAL_ERROR "KINTRAJ_WITH_OPENNI2=ON but OpenNI2 was not found (apt-get install libopenni2-dev)")
  endif()
endif()
set(KINTRAJ_HAVE_OPENNI2 ${KINTRAJ_HAVE_OPENNI2} PARENT_SCOPE)

# The programs' shared command-line layer (examples/common/cli.hpp) is CLI11 (Debian
# libcli11-dev, header-only); the library headers never depend on it.
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
  if(NOT CLI11_INCLUDE_DIR)
    message(FATAL_ERROR "the programs need CLI11 (apt-get install libcli11-dev, or -DKINTRAJ_BUILD_EXAMPLES=OFF)")
  endif()
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 SYSTEM INTERFACE "${CLI11_INCLUDE_DIR}")
endif()

foreach(src IN LISTS _examples)
  get_filename_component(name "${src}" NAME_WE)
  if(name MATCHES "openni2|capture")
    if(NOT KINTRAJ_HAVE_OPENNI2)
      continue()
    endif()
  endif()
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE kintraj::kintraj CLI11::CLI11)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/common")
  # The quickstarts and custom_term read the shared data by default; the kintraj_* programs
  # take the data path from the command line or KINTRAJ_DATA_DIR in the environment.
  if(NOT name MATCHES "^kintraj_")
    target_compile_definitions(${name} PRIVATE KINTRAJ_DEFAULT_DATA_DIR="${KINTRAJ_DATA_DIR}")
  endif()
  if(name MATCHES "openni2|capture")
    target_include_directories(${name} SYSTEM PRIVATE "${OPENNI2_INCLUDE_DIR}")
    target_link_libraries(${name} PRIVATE "${OPENNI2_LIBRARY}")
  endif()
endforeach()

# The evaluation against OpenCV's optical-flow peers needs the contrib optflow module
# (DeepFlow, DualTVL1); the library itself does not.
if(TARGET kintraj_flow_eval)
  if(TARGET opencv_optflow)
    target_link_libraries(kintraj_flow_eval PRIVATE opencv_optflow)
    target_compile_definitions(kintraj_flow_eval PRIVATE KINTRAJ_HAVE_OPTFLOW=1)
  endif()
endif()

# kintraj_track writes videos (cv::VideoWriter), the only program that needs videoio.
if(TARGET kintraj_track)
  find_package(OpenCV 4 REQUIRED COMPONENTS videoio)
  target_link_libraries(kintraj_track PRIVATE opencv_videoio)
endif()

# kintraj_capture shows a window (cv::imshow) with --show: it alone needs highgui.
if(TARGET kintraj_capture)
  find_package(OpenCV 4 REQUIRED COMPONENTS highgui)
  target_link_libraries(kintraj_capture PRIVATE opencv_highgui)
endif()

# The TUM pair's reference flow comes from OpenCV's RGB-D odometry (contrib module rgbd).
if(TARGET kintraj_flow_eval AND TARGET opencv_rgbd)
  target_link_libraries(kintraj_flow_eval PRIVATE opencv_rgbd)
  target_compile_definitions(kintraj_flow_eval PRIVATE KINTRAJ_HAVE_RGBD=1)
endif()

# The programs are installed to bin/ (component "programs"): every kintraj_* tool configured
# above; quickstart_* and custom_term are examples to read, not tools. OPTIONAL: a build of a
# few targets installs what it built (tests/package checks that each built program is there).
# INSTALL_RPATH_USE_LINK_PATH keeps the folders of non-system libraries (OpenCV or OpenNI2 in
# a conda or vcpkg prefix) on the installed programs' run path; system folders add nothing.
set(_kintraj_programs "")
foreach(src IN LISTS _examples)
  get_filename_component(name "${src}" NAME_WE)
  if(name MATCHES "^kintraj_" AND TARGET ${name})
    list(APPEND _kintraj_programs ${name})
  endif()
endforeach()
if(_kintraj_programs)
  set_target_properties(${_kintraj_programs} PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
  install(TARGETS ${_kintraj_programs} OPTIONAL
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT programs)
endif()
