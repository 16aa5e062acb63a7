# Needs the calibration component (Ceres) and the DEM kernel.
if(NOT TARGET gapstiff::calibration OR NOT TARGET gapstiff::dem)
  message(STATUS "gapstiff-speed-vs-error not built (needs GAPSTIFF_BUILD_CALIBRATION and the DEM)")
  return()
endif()
find_package(CLI11 CONFIG REQUIRED)
find_package(Ceres 2.1 REQUIRED)

# The model and DEM rows: a shared library with hidden symbols, built with the machine's vector
# units (cmake/GapstiffVectorFlags.cmake). It cannot share a binary with libceres (built for
# SSE2): see there and vectorised_rows.hpp.
set(GAPSTIFF_BENCHMARK_FLAGS "" CACHE STRING
    "Extra compile flags for the model and DEM rows of the speed-vs-error program")
set(_vector_flags "${GAPSTIFF_BENCHMARK_FLAGS}")
if("${_vector_flags}" STREQUAL "")
  include(GapstiffVectorFlags)
  gapstiff_vector_flags(_vector_flags)
endif()
add_library(gapstiff_speed_vs_error_rows SHARED vectorised_rows.cpp)
set_target_properties(gapstiff_speed_vs_error_rows PROPERTIES
  OUTPUT_NAME gapstiff-speed-vs-error-rows
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(gapstiff_speed_vs_error_rows PRIVATE gapstiff::core gapstiff::dem)
# ceres/jet.h (header only) for the Jet rows of the model
target_include_directories(gapstiff_speed_vs_error_rows PRIVATE
  $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_libraries(gapstiff_speed_vs_error_rows PRIVATE quadmath)
endif()
target_compile_options(gapstiff_speed_vs_error_rows PRIVATE -O3 ${_vector_flags})
gapstiff_set_warnings(gapstiff_speed_vs_error_rows)

# The program and its calibration rows (Ceres, SSE2 like libceres).
add_executable(gapstiff_speed_vs_error main.cpp)
set_target_properties(gapstiff_speed_vs_error PROPERTIES OUTPUT_NAME gapstiff-speed-vs-error)
target_link_libraries(gapstiff_speed_vs_error PRIVATE gapstiff_speed_vs_error_rows
                      gapstiff::calibration CLI11::CLI11)
target_compile_options(gapstiff_speed_vs_error PRIVATE -O3)
gapstiff_set_warnings(gapstiff_speed_vs_error)
if(GAPSTIFF_INSTALL)
  file(RELATIVE_PATH _lib_from_bin "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(gapstiff_speed_vs_error PROPERTIES
    INSTALL_RPATH "$ORIGIN/${_lib_from_bin}")
  install(TARGETS gapstiff_speed_vs_error RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS gapstiff_speed_vs_error_rows LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
