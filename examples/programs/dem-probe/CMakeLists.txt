# gapstiff-dem-probe: probe a LAMMPS or gapstiff packing.
add_executable(gapstiff-dem-probe main.cpp)
target_link_libraries(gapstiff-dem-probe PRIVATE gapstiff::dem CLI11::CLI11)
gapstiff_set_warnings(gapstiff-dem-probe)
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff-dem-probe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
