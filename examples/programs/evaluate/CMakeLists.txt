# gapstiff-evaluate: G for one state or every row of a CSV of states.
add_executable(gapstiff_evaluate evaluate.cpp)
set_target_properties(gapstiff_evaluate PROPERTIES OUTPUT_NAME gapstiff-evaluate)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(gapstiff_evaluate PRIVATE gapstiff::core CLI11::CLI11 nlohmann_json::nlohmann_json)
gapstiff_set_warnings(gapstiff_evaluate)
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff_evaluate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
