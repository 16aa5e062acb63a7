# The Python module: the package gapstiff (gapstiff/__init__.py, its stub __init__.pyi, py.typed)
# around the pybind11 extension gapstiff._gapstiff, built for one interpreter with numpy.
#
# Interpreter: Python3_EXECUTABLE, by default Debian's /usr/bin/python3 (python3-numpy,
# python3-pybind11); another `python3` earlier on the PATH (pyenv, a venv) is not taken unless
# named: -DPython3_EXECUTABLE=/path/to/python3 (it needs numpy, pybind11 and its headers).
# Build tree: PYTHONPATH=<build>/python. Install: <prefix>/${GAPSTIFF_PYTHON_INSTALL_DIR}.
if(NOT GAPSTIFF_BUILD_PYTHON)
  message(STATUS "gapstiff: Python module not built (GAPSTIFF_BUILD_PYTHON is OFF)")
  return()
endif()
if(GAPSTIFF_SANITIZED OR CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  message(STATUS "gapstiff: Python module skipped (a sanitized module needs an interpreter "
                 "started with the sanitizer's runtime)")
  return()
endif()

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The interpreter the Python module is built for (it needs numpy)")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  set(_missing "")
  if(NOT Python3_Interpreter_FOUND)
    list(APPEND _missing "a Python 3 interpreter")
  endif()
  if(NOT Python3_Development.Module_FOUND)
    list(APPEND _missing "the Python headers (python3-dev)")
  endif()
  if(NOT Python3_NumPy_FOUND)
    list(APPEND _missing "numpy (python3-numpy)")
  endif()
  if(Python3_FOUND AND NOT pybind11_FOUND)
    list(APPEND _missing "pybind11 (pybind11-dev, python3-pybind11)")
  endif()
  list(JOIN _missing ", " _missing)
  message(STATUS "gapstiff: Python module skipped (not found: ${_missing})")
  return()
endif()
message(STATUS "gapstiff: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, "
               "numpy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")

set(GAPSTIFF_PYTHON_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL
    "The build tree's PYTHONPATH for the gapstiff package")
set(_package "${GAPSTIFF_PYTHON_DIR}/gapstiff")

# NO_EXTRAS: no link-time optimisation (GCC's LTO link step compiles without the vector flags
# below: the array kernel ran at half speed).
pybind11_add_module(gapstiff_python MODULE NO_EXTRAS module.cpp model.cpp types.cpp errors.cpp
                    fit.cpp)
# The hypoelastic update over arrays of Gauss points (gapstiff.hypoelastic_update).
target_sources(gapstiff_python PRIVATE elasticity.cpp)
target_link_libraries(gapstiff_python PRIVATE gapstiff::core nlohmann_json::nlohmann_json)
set_target_properties(gapstiff_python PROPERTIES
  OUTPUT_NAME _gapstiff
  LIBRARY_OUTPUT_DIRECTORY "${_package}")
gapstiff_set_warnings(gapstiff_python)
# The machine's vector units (the array kernels' speed; cmake/GapstiffVectorFlags.cmake), unless
# GAPSTIFF_PYTHON_FLAGS says otherwise ("-mno-avx" or any flags, e.g. for a portable module).
set(GAPSTIFF_PYTHON_FLAGS "" CACHE STRING "Compile flags for the Python module (default: the machine's vector units)")
set(GAPSTIFF_PYTHON_VECTOR_FLAGS "${GAPSTIFF_PYTHON_FLAGS}")
if("${GAPSTIFF_PYTHON_VECTOR_FLAGS}" STREQUAL "")
  include(GapstiffVectorFlags)
  gapstiff_vector_flags(GAPSTIFF_PYTHON_VECTOR_FLAGS)
endif()
set(GAPSTIFF_PYTHON_VECTOR_FLAGS "${GAPSTIFF_PYTHON_VECTOR_FLAGS}" CACHE INTERNAL
    "The Python module's vector flags (the benchmark's C++ side is built with the same)")
# No contraction of a * b + c into FMA instructions: a number goes through the same arithmetic as
# in the library's programs (built without FMA), so the module's scalar results equal theirs bit
# for bit; the array kernels use the vector units' FMA explicitly.
target_compile_options(gapstiff_python PRIVATE ${GAPSTIFF_PYTHON_VECTOR_FLAGS} -ffp-contract=off)

# gapstiff._calibration: the fits (Ceres), when the calibration component is built. Without the
# vector flags: Ceres (built for SSE2) frees Eigen storage with free(), which an AVX build
# allocates aligned.
set(_extensions gapstiff_python)
if(TARGET gapstiff::calibration)
  pybind11_add_module(gapstiff_python_calibration MODULE NO_EXTRAS calibration.cpp columns.cpp
                      errors.cpp)
  target_link_libraries(gapstiff_python_calibration PRIVATE gapstiff::calibration)
  set_target_properties(gapstiff_python_calibration PROPERTIES
    OUTPUT_NAME _calibration
    LIBRARY_OUTPUT_DIRECTORY "${_package}")
  gapstiff_set_warnings(gapstiff_python_calibration)
  add_dependencies(gapstiff_python gapstiff_python_calibration)
  list(APPEND _extensions gapstiff_python_calibration)
else()
  message(STATUS "gapstiff: Python calibration (gapstiff.calibrate) skipped: no calibration "
                 "component (Ceres)")
endif()

# gapstiff._dem: the probe of a packing (gapstiff.dem.probe), when the DEM component is built;
# with the DEM programs' flags, so that a probe gives what gapstiff-dem-probe gives.
if(TARGET gapstiff::dem)
  pybind11_add_module(gapstiff_python_dem MODULE NO_EXTRAS dem.cpp errors.cpp)
  target_link_libraries(gapstiff_python_dem PRIVATE gapstiff::dem)
  set_target_properties(gapstiff_python_dem PROPERTIES
    OUTPUT_NAME _dem
    LIBRARY_OUTPUT_DIRECTORY "${_package}")
  gapstiff_set_warnings(gapstiff_python_dem)
  add_dependencies(gapstiff_python gapstiff_python_dem)
  list(APPEND _extensions gapstiff_python_dem)
else()
  message(STATUS "gapstiff: Python DEM probe (gapstiff.dem) skipped: no DEM component")
endif()

# The pure-Python files of the package, beside the extension.
set(_package_files gapstiff/__init__.py gapstiff/__init__.pyi gapstiff/units.pyi gapstiff/py.typed
                   gapstiff/dem.py gapstiff/dem.pyi)
foreach(_file IN LISTS _package_files)
  configure_file(${_file} "${GAPSTIFF_PYTHON_DIR}/${_file}" COPYONLY)
endforeach()

if(GAPSTIFF_INSTALL)
  set(GAPSTIFF_PYTHON_INSTALL_DIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages" CACHE STRING
      "Where the gapstiff package goes, relative to the install prefix")
  install(TARGETS ${_extensions} LIBRARY DESTINATION "${GAPSTIFF_PYTHON_INSTALL_DIR}/gapstiff"
          COMPONENT python)
  list(TRANSFORM _package_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
  install(FILES ${_package_files} DESTINATION "${GAPSTIFF_PYTHON_INSTALL_DIR}/gapstiff"
          COMPONENT python)
endif()
