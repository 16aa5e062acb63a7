# gapstiff tests: one Catch2 v2 executable per component, each TEST_CASE a CTest test.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# gapstiff_add_catch_test(<name> SOURCES ... LIBS ...): a Catch2 test executable registered with
# CTest through catch_discover_tests.
function(gapstiff_add_catch_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain ${ARG_LIBS})
  gapstiff_set_warnings(${name})
  # --warn NoTests: a CTest entry whose name selects no test case fails instead of passing
  # silently (a ';' in a test name splits it into two entries that select nothing)
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests
                       PROPERTIES ${ARG_PROPERTIES})
endfunction()

# Folders mirror include/gapstiff (core, io, calibration, dem) and examples/ (adapters, programs);
# each folder's tests carry its name as a CTest label: `ctest -L dem`.
# A component built without (GAPSTIFF_BUILD_CALIBRATION, _DEM, _EXAMPLES off) has no tests; the
# strict-warning header checks (tidy) are compile checks, which the sanitizer builds leave out.
option(GAPSTIFF_HEADER_CHECKS "Build the strict-warning header checks of tests/tidy" ON)
foreach(component core io calibration dem adapters programs package tidy)
  if((component STREQUAL "calibration" AND NOT TARGET gapstiff::calibration)
     OR (component STREQUAL "dem" AND NOT TARGET gapstiff::dem)
     OR (component STREQUAL "programs" AND NOT GAPSTIFF_BUILD_EXAMPLES)
     OR (component STREQUAL "tidy" AND NOT GAPSTIFF_HEADER_CHECKS))
    continue()
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()
