# gapstiff-dem-benchmark: the DEM kernel's speed (pair updates/s, particle-steps/s, bytes per
# particle) and the probes' times.
add_executable(gapstiff-dem-benchmark main.cpp)
target_link_libraries(gapstiff-dem-benchmark PRIVATE gapstiff::dem CLI11::CLI11)
gapstiff_set_warnings(gapstiff-dem-benchmark)
if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff-dem-benchmark RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
