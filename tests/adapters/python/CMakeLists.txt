# The Python module (examples/adapters/python), tested with pytest from Debian's interpreter (the
# one the module is built for): one CTest test per file, and the package installed into a
# prefix of its own and imported from there.
set_property(DIRECTORY PROPERTY LABELS adapters python)
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
                RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(STATUS "gapstiff: Python module tests skipped (no pytest for ${Python3_EXECUTABLE}: "
                 "python3-pytest)")
  return()
endif()

set(_environment
  "PYTHONPATH=${GAPSTIFF_PYTHON_DIR}"
  "PYTHONDONTWRITEBYTECODE=1"
  "GAPSTIFF_DATA_DIR=${PROJECT_SOURCE_DIR}/examples/data"
  "GAPSTIFF_EVALUATE=$<TARGET_FILE:gapstiff_evaluate>")
set(_files model arrays refusals resources stub)
if(TARGET gapstiff_python_calibration AND TARGET gapstiff_calibrate)
  list(APPEND _files calibration fit)
  list(APPEND _environment "GAPSTIFF_CALIBRATE=$<TARGET_FILE:gapstiff_calibrate>")
endif()
if(TARGET gapstiff_python_dem AND TARGET gapstiff-dem-probe)
  list(APPEND _files dem examples)
  list(APPEND _environment "GAPSTIFF_DEM_PROBE=$<TARGET_FILE:gapstiff-dem-probe>"
       "GAPSTIFF_DEM_PACKING=${PROJECT_SOURCE_DIR}/tests/dem/data/lammps-written-160.data.gz"
       "OMP_NUM_THREADS=1")
endif()
# The hypoelastic update against the UMAT, called through its C ABI (umat_caller.py).
if(TARGET gapstiff_umat)
  list(APPEND _files elasticity)
  list(APPEND _environment "GAPSTIFF_UMAT_LIBRARY=$<TARGET_FILE:gapstiff_umat>")
endif()
foreach(_file IN LISTS _files)
  add_test(NAME python:${_file}
           COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                   "${CMAKE_CURRENT_SOURCE_DIR}/test_${_file}.py"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python:${_file} PROPERTIES ENVIRONMENT "${_environment}")
endforeach()

# Installed: `cmake --install --component python` into a fresh prefix, then imported from there
# (nothing of the build tree on the path).
if(NOT GAPSTIFF_INSTALL)
  return()
endif()
set(_prefix "${CMAKE_CURRENT_BINARY_DIR}/prefix")
add_test(NAME python:install-clean COMMAND ${CMAKE_COMMAND} -E rm -rf "${_prefix}")
add_test(NAME python:install
  COMMAND ${CMAKE_COMMAND} --install "${PROJECT_BINARY_DIR}" --prefix "${_prefix}"
          --component python)
add_test(NAME python:installed-import
         COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                 "${CMAKE_CURRENT_SOURCE_DIR}/test_installed.py"
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(python:install-clean PROPERTIES FIXTURES_SETUP python_clean)
set_tests_properties(python:install PROPERTIES FIXTURES_REQUIRED python_clean
                     FIXTURES_SETUP python_installed)
set_tests_properties(python:installed-import PROPERTIES
  FIXTURES_REQUIRED python_installed
  ENVIRONMENT "PYTHONPATH=${_prefix}/${GAPSTIFF_PYTHON_INSTALL_DIR};PYTHONDONTWRITEBYTECODE=1;GAPSTIFF_INSTALL_PREFIX=${_prefix};GAPSTIFF_PYTHON_INSTALL_DIR=${GAPSTIFF_PYTHON_INSTALL_DIR}")
set_tests_properties(python:install-clean python:install python:installed-import
                     PROPERTIES RESOURCE_LOCK python_prefix)
