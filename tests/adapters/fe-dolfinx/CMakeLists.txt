# The law in dolfinx 0.5 (examples/adapters/fe-dolfinx), with pytest from the Python module's
# interpreter: one CTest test, one process (dolfinx is imported once, its forms compiled once
# into FFCx's cache). Without dolfinx the test reports itself skipped, with the reason.
set_property(DIRECTORY PROPERTY LABELS adapters python fe)
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
                RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  return()
endif()
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import dolfinx, slepc4py"
                RESULT_VARIABLE _no_dolfinx OUTPUT_QUIET ERROR_QUIET)
if(_no_dolfinx)
  message(STATUS "gapstiff: the dolfinx FE tests will be skipped (dolfinx or slepc4py does not "
                 "import in ${Python3_EXECUTABLE}; Debian: python3-dolfinx-real)")
endif()
add_test(NAME fe-dolfinx
         COMMAND "${Python3_EXECUTABLE}" -m pytest -q -rs -p no:cacheprovider
                 "${CMAKE_CURRENT_SOURCE_DIR}/test_fe_dolfinx.py"
         WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(fe-dolfinx PROPERTIES
  ENVIRONMENT "PYTHONPATH=${GAPSTIFF_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;OMP_NUM_THREADS=1;GAPSTIFF_UMAT_LIBRARY=$<TARGET_FILE:gapstiff_umat>"
  SKIP_REGULAR_EXPRESSION "dolfinx is not installed"
  TIMEOUT 300)
