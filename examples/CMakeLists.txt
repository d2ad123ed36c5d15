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

foreach(src IN LISTS _examples)
  get_filename_component(name "${src}" NAME_WE)
  if(name MATCHES "openni2|capture")
    if(NOT KINTRAJ_HAVE_OPENNI2)
      continue()
    endif()
  endif()
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE kintraj::kintraj)
  target_compile_definitions(${name} PRIVATE KINTRAJ_DEFAULT_DATA_DIR="${KINTRAJ_DATA_DIR}")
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
