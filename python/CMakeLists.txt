# The `kintraj` Python module (pybind11): a compiled extension `kintraj._kintraj` and the pure
# Python package `kintraj` around it.  Built into ${CMAKE_CURRENT_BINARY_DIR}/kintraj, so
# PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} imports the build tree; installed in component `python`.
#
# The interpreter: Python3_EXECUTABLE when given; otherwise the first of `python3` on PATH and
# /usr/bin/python3 that imports numpy (a pyenv or virtualenv python3 without numpy on PATH
# would make FindPython3's NumPy component fail while the system python3 has it).

function(_kintraj_python_imports exe modules out)
  execute_process(COMMAND "${exe}" -c "import ${modules}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(${out} TRUE PARENT_SCOPE)
  else()
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

if(NOT Python3_EXECUTABLE)
  find_program(_kintraj_path_python3 NAMES python3 NO_CACHE)
  set(_kintraj_chosen "")
  foreach(candidate IN ITEMS "${_kintraj_path_python3}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      _kintraj_python_imports("${candidate}" numpy _ok)
      if(_ok)
        set(_kintraj_chosen "${candidate}")
        break()
      endif()
    endif()
  endforeach()
  if(_kintraj_chosen)
    set(Python3_EXECUTABLE "${_kintraj_chosen}" CACHE FILEPATH "The Python interpreter of the kintraj module")
  endif()
endif()

find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)  # after Python3: pybind11 then uses FindPython3's targets
endif()
set(_kintraj_python_hint
    "On Debian: apt-get install pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest "
    "(scripts/install-deps.sh), or pass -DPython3_EXECUTABLE=<a python3 with numpy>, or configure with "
    "-DKINTRAJ_BUILD_PYTHON=OFF.")
if(NOT Python3_FOUND)
  message(FATAL_ERROR "KINTRAJ_BUILD_PYTHON is ON but no Python 3 with numpy and its C headers was found "
    "(interpreter tried: '${Python3_EXECUTABLE}').  " ${_kintraj_python_hint})
elseif(NOT pybind11_FOUND)
  message(FATAL_ERROR "KINTRAJ_BUILD_PYTHON is ON but pybind11's CMake package was not found.  " ${_kintraj_python_hint})
endif()
message(STATUS "kintraj Python module: ${Python3_EXECUTABLE} (${Python3_VERSION}, numpy ${Python3_NumPy_VERSION}), pybind11 ${pybind11_VERSION}")

# Three translation units (each includes most of the library: ~1-2 min and ~1.5 GB to compile):
# frames, flow and tracking; kinematics and the classifier; one video's extraction.
# NO_EXTRAS: no LTO or strip (LTO of these TUs costs more memory than the build machine spares).
pybind11_add_module(kintraj_python MODULE NO_EXTRAS
  src/kintraj_module.cpp
  src/learn_bindings.cpp
  src/extraction_bindings.cpp)
target_link_libraries(kintraj_python PRIVATE kintraj::kintraj)
set_target_properties(kintraj_python PROPERTIES
  OUTPUT_NAME _kintraj
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/kintraj")

# The pure Python part, copied next to the extension (re-copied when it changes).
set(KINTRAJ_PYTHON_SOURCES __init__.py features.py)
foreach(f IN LISTS KINTRAJ_PYTHON_SOURCES)
  configure_file(kintraj/${f} "${CMAKE_CURRENT_BINARY_DIR}/kintraj/${f}" COPYONLY)
endforeach()

# Install: <prefix>/<the interpreter's platlib relative to its prefix>: lib/python3.11/dist-packages
# on Debian (whose default scheme, posix_local, adds a "local/" that the CMake prefix stands
# for; on sys.path for the prefixes /usr and /usr/local), lib/python3.X/site-packages elsewhere.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c "
import sysconfig
scheme = sysconfig.get_default_scheme() if hasattr(sysconfig, 'get_default_scheme') else 'posix_prefix'
p = sysconfig.get_path('platlib', scheme, vars={'base': '', 'platbase': ''}).lstrip('/')
print(p[len('local/'):] if scheme == 'posix_local' and p.startswith('local/') else p)
"
  OUTPUT_VARIABLE _kintraj_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _kintraj_platlib)
  set(_kintraj_platlib "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(KINTRAJ_PYTHON_INSTALL_DIR "${_kintraj_platlib}" CACHE STRING
    "Where `cmake --install` puts the kintraj Python package, relative to the prefix")
install(TARGETS kintraj_python LIBRARY DESTINATION "${KINTRAJ_PYTHON_INSTALL_DIR}/kintraj" COMPONENT python)
list(TRANSFORM KINTRAJ_PYTHON_SOURCES PREPEND kintraj/ OUTPUT_VARIABLE _kintraj_py_files)
install(FILES ${_kintraj_py_files} DESTINATION "${KINTRAJ_PYTHON_INSTALL_DIR}/kintraj" COMPONENT python)

if(KINTRAJ_BUILD_TESTS)
  _kintraj_python_imports("${Python3_EXECUTABLE}" pytest _has_pytest)
  if(NOT _has_pytest)
    message(WARNING "${Python3_EXECUTABLE} has no pytest (Debian: python3-pytest): the Python tests are not registered")
  else()
    # -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing is written into the source tree.
    add_test(NAME python.pytest
      COMMAND "${Python3_EXECUTABLE}" -m pytest -v -rs -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    # The programs the extraction tests run (when the examples are built; else those tests skip).
    set(_kintraj_programs "")
    foreach(prog IN ITEMS kintraj_gesture kintraj_synth)
      if(TARGET ${prog})
        string(TOUPPER "${prog}" var)
        string(REPLACE "KINTRAJ_" "KINTRAJ_PROGRAM_" var "${var}")
        string(APPEND _kintraj_programs ";${var}=$<TARGET_FILE:${prog}>")
      endif()
    endforeach()
    set_tests_properties(python.pytest PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;KINTRAJ_DATA_DIR=${KINTRAJ_DATA_DIR};KINTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}${_kintraj_programs}"
      TIMEOUT 600 LABELS python)
    # `cmake --install --component python` into a scratch prefix, then import from there.
    add_test(NAME python.install_component
      COMMAND "${CMAKE_COMMAND}"
        -DBINARY_DIR=${PROJECT_BINARY_DIR}
        -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-test
        -DPACKAGE_DIR=${KINTRAJ_PYTHON_INSTALL_DIR}
        -DPYTHON=${Python3_EXECUTABLE}
        -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/install_test.cmake")
    set_tests_properties(python.install_component PROPERTIES LABELS python TIMEOUT 120)
  endif()
endif()
