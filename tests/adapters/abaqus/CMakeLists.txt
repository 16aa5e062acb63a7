# The UMAT (libgapstiff_umat) as an FE code calls it: through dlopen and its C header, from
# Fortran (CALL UMAT, CHARACTER*80 hidden length, column-major), and through the driver.
set_property(DIRECTORY PROPERTY LABELS adapters abaqus)
find_package(Threads REQUIRED)
gapstiff_add_catch_test(umat_tests SOURCES test_umat.cpp
                        LIBS gapstiff::core gapstiff_umat Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(umat_tests PRIVATE
  "GAPSTIFF_UMAT_LIBRARY=\"$<TARGET_FILE:gapstiff_umat>\"")

# The driver, run as a user would, with its self-check (table + picture).
if(TARGET gapstiff_umat_driver)
  find_program(GAPSTIFF_GNUPLOT gnuplot)
  if(GAPSTIFF_GNUPLOT)
    set(_plot "")
  else()
    set(_plot "--no-plot")
  endif()
  add_test(NAME umat_driver:paths
           COMMAND gapstiff_umat_driver --check ${_plot}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/driver-paths)
  foreach(_rule forward-euler backward-euler)
    add_test(NAME umat_driver:paths-${_rule}
             COMMAND gapstiff_umat_driver --check --no-plot --rule ${_rule}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/driver-paths-${_rule})
  endforeach()
  unset(_rule)
  unset(_plot)
endif()

include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  add_executable(umat_fortran_caller fortran_caller.f90)
  target_link_libraries(umat_fortran_caller PRIVATE gapstiff_umat)
  add_test(NAME umat_fortran_caller COMMAND umat_fortran_caller)
endif()
