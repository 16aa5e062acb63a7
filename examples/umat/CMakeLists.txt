# The Abaqus/Standard-style UMAT (shared library libgapstiff_umat) and its driver.
add_library(gapstiff_umat SHARED umat.cpp)
target_link_libraries(gapstiff_umat PRIVATE gapstiff::core)
target_include_directories(gapstiff_umat PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
# Export only umat_ and gapstiff_umat_set_log_handler (marked in gapstiff_umat.h).
set_target_properties(gapstiff_umat PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  POSITION_INDEPENDENT_CODE ON)
gapstiff_set_warnings(gapstiff_umat)

find_package(CLI11 CONFIG REQUIRED)
add_executable(gapstiff_umat_driver driver.cpp)
set_target_properties(gapstiff_umat_driver PROPERTIES OUTPUT_NAME gapstiff-umat-driver)
target_link_libraries(gapstiff_umat_driver PRIVATE gapstiff_umat gapstiff::core CLI11::CLI11)
gapstiff_set_warnings(gapstiff_umat_driver)
# The driver finds libgapstiff_umat next to it once installed.
set_target_properties(gapstiff_umat_driver PROPERTIES
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS gapstiff_umat gapstiff_umat_driver
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES gapstiff_umat.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
