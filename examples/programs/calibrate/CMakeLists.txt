# gapstiff-calibrate (the lab engineer's calibration) and gapstiff-generate-data (synthetic data).
add_executable(gapstiff_calibrate main.cpp)
set_target_properties(gapstiff_calibrate PROPERTIES OUTPUT_NAME gapstiff-calibrate)
target_link_libraries(gapstiff_calibrate PRIVATE gapstiff::calibration CLI11::CLI11 nlohmann_json::nlohmann_json)
gapstiff_set_warnings(gapstiff_calibrate)

# The generator does not need Ceres (synthetic.hpp uses the core only).
add_executable(gapstiff_generate_data generate_data.cpp)
set_target_properties(gapstiff_generate_data PROPERTIES OUTPUT_NAME gapstiff-generate-data)
target_link_libraries(gapstiff_generate_data PRIVATE gapstiff::core CLI11::CLI11)
gapstiff_set_warnings(gapstiff_generate_data)

if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff_calibrate gapstiff_generate_data RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(_calibration_data dem-spherical dem-natural gonzalez-hurtado-newson ruan-et-al)
  list(TRANSFORM _calibration_data PREPEND "${GAPSTIFF_DATA_DIR}/")
  list(TRANSFORM _calibration_data APPEND ".csv")
  install(FILES ${_calibration_data} DESTINATION ${CMAKE_INSTALL_DATADIR}/gapstiff/data)
endif()
