# The Python module's benchmark (not a test): bench_model.py times gapstiff.shear_modulus on 10^6
# states against the same call in C++ (shear_modulus_cpp, built with the module's compile flags)
# and against numpy's formula, side by side in one run:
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
add_custom_target(python-benchmark
  COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${GAPSTIFF_PYTHON_DIR}"
          "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/bench_model.py"
          --cpp "$<TARGET_FILE:gapstiff_bench_python_cpp>"
  DEPENDS gapstiff_python gapstiff_bench_python_cpp
  COMMENT "gapstiff: the Python module against C++ and numpy"
  VERBATIM USES_TERMINAL)
