set_property(DIRECTORY PROPERTY LABELS tidy)
# Every public header, instantiated for every scalar type, compiled with the strictest warning
# set (-Wconversion -Wshadow on top of the project's): the headers must stay clean under it.
add_executable(all_headers all_headers.cpp)
target_link_libraries(all_headers PRIVATE gapstiff::core)
gapstiff_set_warnings(all_headers)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(all_headers PRIVATE -Wconversion -Wsign-conversion -Wshadow -Werror)
endif()
add_test(NAME headers:instantiate-all COMMAND all_headers)

# The same for every header of the DEM kernel (include/gapstiff/dem/, with its linalg/).
if(TARGET gapstiff::dem)
  add_executable(dem_headers dem_headers.cpp)
  target_link_libraries(dem_headers PRIVATE gapstiff::dem)
  gapstiff_set_warnings(dem_headers)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(dem_headers PRIVATE -Wconversion -Wsign-conversion -Wshadow -Werror)
  endif()
  add_test(NAME headers:instantiate-dem COMMAND dem_headers)
  set_tests_properties(headers:instantiate-dem PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endif()
