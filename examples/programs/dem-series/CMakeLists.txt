# gapstiff-dem-series: the paper's Table 1 case list regenerated with the DEM kernel.
add_executable(gapstiff-dem-series main.cpp)
target_link_libraries(gapstiff-dem-series PRIVATE gapstiff::dem CLI11::CLI11)
gapstiff_set_warnings(gapstiff-dem-series)
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff-dem-series RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
