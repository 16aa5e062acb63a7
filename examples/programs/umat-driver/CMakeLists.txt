# gapstiff-umat-driver: calls the UMAT as an FE code does over stress paths (table + picture).
add_executable(gapstiff_umat_driver main.cpp)
set_target_properties(gapstiff_umat_driver PROPERTIES OUTPUT_NAME gapstiff-umat-driver)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(gapstiff_umat_driver PRIVATE gapstiff_umat gapstiff::core CLI11::CLI11
                      nlohmann_json::nlohmann_json)
gapstiff_set_warnings(gapstiff_umat_driver)
# The driver finds libgapstiff_umat next to it once installed.
set_target_properties(gapstiff_umat_driver PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff_umat_driver RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
