# The Python module's benchmark (not a test): bench_model.py times gapstiff.shear_modulus on 10^6
# states against the same call in C++ (shear_modulus_cpp, built with the module's compile flags)
# and against numpy's formula, side by side in one run, and gapstiff.calibrate on the 30 rows of
# examples/data/dem-spherical.csv against the same fit in C++ (calibration_cpp):
#   cmake --build build/release --target python-benchmark
if(NOT TARGET gapstiff_python)
  return()
endif()
add_executable(gapstiff_bench_python_cpp shear_modulus_cpp.cpp)
set_target_properties(gapstiff_bench_python_cpp PROPERTIES
  OUTPUT_NAME gapstiff-bench-python-cpp)
target_link_libraries(gapstiff_bench_python_cpp PRIVATE gapstiff::core)
target_compile_options(gapstiff_bench_python_cpp PRIVATE ${GAPSTIFF_PYTHON_VECTOR_FLAGS}
                       -ffp-contract=off)
gapstiff_set_warnings(gapstiff_bench_python_cpp)
set(_calibration_arguments "")
set(_calibration_target "")
if(TARGET gapstiff_python_calibration)
  add_executable(gapstiff_bench_python_calibration calibration_cpp.cpp)
  set_target_properties(gapstiff_bench_python_calibration PROPERTIES
    OUTPUT_NAME gapstiff-bench-python-calibration)
  target_link_libraries(gapstiff_bench_python_calibration PRIVATE gapstiff::calibration)
  gapstiff_set_warnings(gapstiff_bench_python_calibration)
  set(_calibration_arguments --calibration-cpp "$<TARGET_FILE:gapstiff_bench_python_calibration>"
      --calibration-data "${PROJECT_SOURCE_DIR}/examples/data/dem-spherical.csv")
  set(_calibration_target gapstiff_bench_python_calibration)
endif()
add_custom_target(python-benchmark
  COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${GAPSTIFF_PYTHON_DIR}"
          "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/bench_model.py"
          --cpp "$<TARGET_FILE:gapstiff_bench_python_cpp>" ${_calibration_arguments}
  DEPENDS gapstiff_python gapstiff_bench_python_cpp ${_calibration_target}
  COMMENT "gapstiff: the Python module against C++ and numpy"
  VERBATIM USES_TERMINAL)
