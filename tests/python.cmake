# python.cmake: the Python package's tests (python/tests/test_*.py, pytest:
# Debian's python3-pytest), one CTest python.NAME per file, run by
# tests/pytest_ctest.py against the package in the source tree (PYTHONPATH),
# with the programs they compare with: `yawsweep` (lookup, point, run) and
# ys_table_tool (tables computed in-process). A line "# ctest-timeout: S" in
# a file sets its timeout (default 120 s). Exit 77 is a skip: pytest
# missing, or every test of the file skipped (FLORIS not found, matplotlib
# missing), each with its reason. python.install installs the package into
# a fresh virtual environment offline and runs a test file from there.
set(YS_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for the Python tests")
set(YS_FLORIS_DIR "${YS_SHARED_DIR}/vendor/floris-4.4.2" CACHE PATH "FLORIS 4.4 for the bridge tests")
file(GLOB _py_tests RELATIVE ${PROJECT_SOURCE_DIR}/python/tests CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/python/tests/test_*.py)
set(_py_env
  # the workers' shared root tables, in the build tree (not /dev/shm)
  "YAWSWEEP_TABLE_CACHE=${CMAKE_CURRENT_BINARY_DIR}/python/table-cache"
  "YS_EXE=$<TARGET_FILE:yawsweep>" "YS_TOOL=$<TARGET_FILE:ys_table_tool>"
  "YS_SOURCE=${PROJECT_SOURCE_DIR}" "YS_FLORIS=${YS_FLORIS_DIR}" "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1" "YS_SANITIZED=$<BOOL:${YS_SANITIZE}>")
foreach(t IN LISTS _py_tests)
  get_filename_component(name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" name "${name}")
  set(timeout 120)
  file(STRINGS ${PROJECT_SOURCE_DIR}/python/tests/${t} line REGEX "^# ctest-timeout: [0-9]+$"
       LIMIT_COUNT 1)
  if(line)
    string(REGEX REPLACE "^# ctest-timeout: " "" timeout "${line}")
  endif()
  add_test(NAME python.${name}
           COMMAND ${YS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pytest_ctest.py
                   ${PROJECT_SOURCE_DIR}/python/tests/${t})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT ${timeout} SKIP_RETURN_CODE 77
    ENVIRONMENT "${_py_env};PYTHONPATH=${PROJECT_SOURCE_DIR}/python;YS_WORK=${CMAKE_CURRENT_BINARY_DIR}/python/${name}")
endforeach()
add_test(NAME python.install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python_install.sh)
set_tests_properties(python.install PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77
  ENVIRONMENT "${_py_env};YS_PYTHON=${YS_PYTHON};YS_WORK=${CMAKE_CURRENT_BINARY_DIR}/python/install")
