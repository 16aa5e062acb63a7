set_property(DIRECTORY PROPERTY LABELS tidy)
# gapstiff_add_header_check(<name> <source> <library>...): a translation unit that includes a
# component's headers and instantiates their templates, compiled with the strictest warning set
# (-Wconversion -Wsign-conversion -Wshadow on top of the project's, as errors) and run as a test.
function(gapstiff_add_header_check name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  gapstiff_set_warnings(${name})
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wconversion -Wsign-conversion -Wshadow -Werror)
  endif()
endfunction()

# Every public header of the core and io, instantiated for every scalar type.
gapstiff_add_header_check(all_headers all_headers.cpp gapstiff::core)
add_test(NAME headers:instantiate-all COMMAND all_headers)

# Every header of the calibration component (Ceres, JSON).
if(TARGET gapstiff::calibration)
  gapstiff_add_header_check(calibration_headers calibration_headers.cpp gapstiff::calibration)
  add_test(NAME headers:instantiate-calibration COMMAND calibration_headers)
endif()

# Every header of the DEM kernel (include/gapstiff/dem/, with its linalg/).
if(TARGET gapstiff::dem)
  gapstiff_add_header_check(dem_headers dem_headers.cpp gapstiff::dem)
  add_test(NAME headers:instantiate-dem COMMAND dem_headers)
  set_tests_properties(headers:instantiate-dem PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endif()
