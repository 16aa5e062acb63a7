# FE integration: elasticity.hpp (always) and the UMAT shared library (when examples are built).
find_package(Ceres 2.1 QUIET)  # header-only use: ceres::Jet derivatives of the update

set(_fe_libs gapstiff::core)
set(_fe_sources test_elasticity.cpp)
if(TARGET gapstiff_umat)
  list(APPEND _fe_sources test_umat.cpp)
  find_package(Threads REQUIRED)
  list(APPEND _fe_libs gapstiff_umat Threads::Threads ${CMAKE_DL_LIBS})
endif()
gapstiff_add_catch_test(fe_tests SOURCES ${_fe_sources} LIBS ${_fe_libs})
if(TARGET gapstiff_umat)
  target_compile_definitions(fe_tests PRIVATE
    GAPSTIFF_HAVE_UMAT=1 "GAPSTIFF_UMAT_LIBRARY=\"$<TARGET_FILE:gapstiff_umat>\"")
endif()
if(TARGET Ceres::ceres)
  target_compile_definitions(fe_tests PRIVATE GAPSTIFF_HAVE_CERES=1)
  target_include_directories(fe_tests PRIVATE
    $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
endif()

# The driver, run as a user would, with its self-check (table + picture).
if(TARGET gapstiff_umat_driver)
  find_program(GAPSTIFF_GNUPLOT gnuplot)
  if(GAPSTIFF_GNUPLOT)
    set(_fe_plot "")
  else()
    set(_fe_plot "--no-plot")
  endif()
  add_test(NAME fe_driver_paths
           COMMAND gapstiff_umat_driver --check ${_fe_plot}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/driver-paths)
  foreach(_fe_rule forward-euler backward-euler)
    add_test(NAME fe_driver_paths_${_fe_rule}
             COMMAND gapstiff_umat_driver --check --no-plot --rule ${_fe_rule}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/driver-paths-${_fe_rule})
  endforeach()
  unset(_fe_rule)
  unset(_fe_plot)
endif()

# A Fortran caller, as Abaqus is one (CALL UMAT, CHARACTER*80 hidden length, column-major).
include(CheckLanguage)
check_language(Fortran)
if(TARGET gapstiff_umat AND CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  add_executable(fe_fortran_caller fortran_caller.f90)
  target_link_libraries(fe_fortran_caller PRIVATE gapstiff_umat)
  add_test(NAME fe_fortran_caller COMMAND fe_fortran_caller)
endif()

# Benchmark (not a test): ns per Gauss-point update, scalar and batched, against linear elasticity.
add_executable(fe_bench bench_fe_update.cpp)
target_link_libraries(fe_bench PRIVATE gapstiff::core)
if(TARGET gapstiff_umat)
  target_link_libraries(fe_bench PRIVATE gapstiff_umat)
  target_compile_definitions(fe_bench PRIVATE GAPSTIFF_HAVE_UMAT=1)
endif()
gapstiff_set_warnings(fe_bench)
unset(_fe_libs)
unset(_fe_sources)
