# The Abaqus/Standard UMAT: libgapstiff_umat (C ABI, gapstiff_umat.h) and the caller helpers of
# its driver and tests (umat_caller.hpp, stress_paths.hpp).
add_library(gapstiff_umat SHARED umat.cpp)
add_library(gapstiff::umat ALIAS gapstiff_umat)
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

if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff_umat LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES gapstiff_umat.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
