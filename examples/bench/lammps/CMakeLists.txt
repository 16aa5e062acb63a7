# gapstiff-dem-lammps-bench: one packing stepped in gapstiff and in LAMMPS side by side.
add_executable(gapstiff-dem-lammps-bench main.cpp)
target_link_libraries(gapstiff-dem-lammps-bench PRIVATE gapstiff::dem CLI11::CLI11)
gapstiff_set_warnings(gapstiff-dem-lammps-bench)
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff-dem-lammps-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
