set_property(DIRECTORY PROPERTY LABELS tidy)
# Every public header, instantiated for every scalar type, compiled with the strictest warning
# set (-Wconversion -Wshadow on top of the project's): the headers must stay clean under it.
# all_headers: the core and io; calibration_headers: the calibration component (Ceres, JSON).
set(_strict -Wconversion -Wsign-conversion -Wshadow -Werror)
add_executable(all_headers all_headers.cpp)
target_link_libraries(all_headers PRIVATE gapstiff::core)
gapstiff_set_warnings(all_headers)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(all_headers PRIVATE ${_strict})
endif()
add_test(NAME headers:instantiate-all COMMAND all_headers)
if(TARGET gapstiff::calibration)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(calibration_headers calibration_headers.cpp)
  target_link_libraries(calibration_headers PRIVATE gapstiff::calibration
                        nlohmann_json::nlohmann_json)
  gapstiff_set_warnings(calibration_headers)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(calibration_headers PRIVATE ${_strict})
  endif()
  add_test(NAME headers:instantiate-calibration COMMAND calibration_headers)
endif()
