# gapstiff-dem-probe (issue 9): probe a LAMMPS or gapstiff packing; gapstiff-dem-lammps-bench:
# side-by-side speed with LAMMPS. Needs CLI11 (libcli11-dev) and nlohmann-json (nlohmann-json3-dev).
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND AND NOT TARGET CLI11::CLI11)
  find_path(GAPSTIFF_CLI11_INCLUDE CLI/CLI.hpp)
  if(NOT GAPSTIFF_CLI11_INCLUDE)
    message(WARNING "gapstiff-dem-probe needs CLI11 (Debian: libcli11-dev); skipped")
    return()
  endif()
  add_library(gapstiff_cli11_probe INTERFACE)
  target_include_directories(gapstiff_cli11_probe INTERFACE "${GAPSTIFF_CLI11_INCLUDE}")
  add_library(CLI11::CLI11 ALIAS gapstiff_cli11_probe)
endif()
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  message(WARNING "gapstiff-dem-probe needs nlohmann-json (Debian: nlohmann-json3-dev); skipped")
  return()
endif()

add_executable(gapstiff-dem-probe main.cpp)
target_link_libraries(gapstiff-dem-probe PRIVATE gapstiff::dem CLI11::CLI11 nlohmann_json::nlohmann_json)
gapstiff_set_warnings(gapstiff-dem-probe)
gapstiff_use_cholmod(gapstiff-dem-probe)

add_executable(gapstiff-dem-lammps-bench lammps_bench.cpp)
target_link_libraries(gapstiff-dem-lammps-bench PRIVATE gapstiff::dem CLI11::CLI11)
gapstiff_set_warnings(gapstiff-dem-lammps-bench)

if(GAPSTIFF_INSTALL)
  install(TARGETS gapstiff-dem-probe gapstiff-dem-lammps-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

