# Installs the `python` component into PREFIX and imports kintraj from there (not the build tree).
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --component python --prefix "${PREFIX}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install --component python failed (${rc})")
endif()
set(ENV{PYTHONPATH} "${PREFIX}/${PACKAGE_DIR}")
execute_process(COMMAND "${PYTHON}" -c
  "import kintraj, sys; p = kintraj.__file__; print(p); sys.exit(0 if p.startswith('${PREFIX}/') and kintraj.Camera.kinect_v1().fx == 525 else 1)"
  WORKING_DIRECTORY "${PREFIX}"  # not the build tree: python -c puts the working directory first on sys.path
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed kintraj package does not import from ${PREFIX}/${PACKAGE_DIR}")
endif()
