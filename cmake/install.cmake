# Installation of kintraj, in three components:
#   development    headers, the CMake package (find_package(kintraj)) and kintraj.pc
#   programs       the kintraj_* tools (installed by examples/CMakeLists.txt)
#   documentation  README.md, CHANGELOG.md, LICENSE and docs/*.md in ${CMAKE_INSTALL_DOCDIR}
# Every file is relocatable: the prefix can be moved after `cmake --install` (conda, vcpkg,
# a tarball). Nothing written here holds an absolute path of the build machine: the exported
# target names its dependencies by imported target, found again by find_dependency, and
# kintraj.pc computes its prefix from its own folder. tests/package checks both from a moved prefix.
# The include folder comes from the HEADERS file set: include/ of the source tree for the build,
# ${_IMPORT_PREFIX}/include once installed (what $<BUILD_INTERFACE:...>/$<INSTALL_INTERFACE:include>
# spell without file sets), so the export holds no include path of its own.

set(KINTRAJ_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cmake/kintraj")

install(TARGETS kintraj EXPORT kintraj-targets
        FILE_SET HEADERS COMPONENT development
        FILE_SET optional_headers COMPONENT development)
install(EXPORT kintraj-targets NAMESPACE kintraj::
        DESTINATION ${KINTRAJ_INSTALL_CMAKEDIR} COMPONENT development)

# The package config finds the same dependencies the build used: the OpenCV modules of
# KINTRAJ_OPENCV_COMPONENTS, and OpenMP only when the exported target links it.
string(JOIN " " KINTRAJ_CONFIG_OPENCV_COMPONENTS ${KINTRAJ_OPENCV_COMPONENTS})
if(OpenMP_CXX_FOUND)
  set(KINTRAJ_CONFIG_WITH_OPENMP ON)
else()
  set(KINTRAJ_CONFIG_WITH_OPENMP OFF)
endif()
configure_package_config_file(cmake/kintraj-config.cmake.in
  "${PROJECT_BINARY_DIR}/kintraj-config.cmake"
  INSTALL_DESTINATION ${KINTRAJ_INSTALL_CMAKEDIR})
# Before 1.0 a minor release may break the API (SemVer 2.0.0, item 4), so a request for 0.1
# accepts 0.1.x only; from 1.0 on this becomes SameMajorVersion. Header-only: ARCH_INDEPENDENT.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/kintraj-config-version.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/kintraj-config.cmake"
              "${PROJECT_BINARY_DIR}/kintraj-config-version.cmake"
        DESTINATION ${KINTRAJ_INSTALL_CMAKEDIR} COMPONENT development)

# kintraj.pc goes to ${CMAKE_INSTALL_DATADIR}/pkgconfig (share/pkgconfig), not LIBDIR: a
# header-only library has no architecture-specific file, which is what share/pkgconfig is for
# (Debian puts eigen3.pc there too), pkg-config searches it by default, and its depth below the
# prefix does not vary with the multiarch LIBDIR (lib/x86_64-linux-gnu), so ${pcfiledir}/../..
# always finds the prefix. The relative path is derived from the folders, not assumed.
set(KINTRAJ_PKGCONFIG_DIR "${CMAKE_INSTALL_DATADIR}/pkgconfig")
if(IS_ABSOLUTE "${KINTRAJ_PKGCONFIG_DIR}")
  set(KINTRAJ_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")  # an absolute DATADIR cannot be relocated
else()
  file(RELATIVE_PATH _kintraj_pc_up "/prefix/${KINTRAJ_PKGCONFIG_DIR}" "/prefix")
  string(REGEX REPLACE "/$" "" _kintraj_pc_up "${_kintraj_pc_up}")
  set(KINTRAJ_PC_PREFIX "\${pcfiledir}/${_kintraj_pc_up}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(KINTRAJ_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(KINTRAJ_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(cmake/kintraj.pc.in "${PROJECT_BINARY_DIR}/kintraj.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/kintraj.pc"
        DESTINATION ${KINTRAJ_PKGCONFIG_DIR} COMPONENT development)

# docs/ keeps its folder under the doc dir, so the README's "docs/design.md" still names a file.
file(GLOB _kintraj_docs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/docs/*.md")
install(FILES README.md CHANGELOG.md LICENSE
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT documentation)
install(FILES ${_kintraj_docs}
        DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT documentation)
