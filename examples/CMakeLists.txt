# Everything built on the library, in rooms that say what they are:
#   adapters/  the doors to other ecosystems, each its own target (abaqus/: the UMAT, a C ABI)
#   programs/  thin command-line programs over the library (installed as gapstiff-<name>)
#   bench/     speed and speed-against-error benchmarks (built, not run by the tests)
#   data/      bundled data sets with their provenance
# Programs land in <build>/bin, shared libraries in <build>/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")

# CLI11 (Debian: libcli11-dev) parses every program's command line.
find_package(CLI11 CONFIG REQUIRED)
# nlohmann-json (Debian: nlohmann-json3-dev) writes the JSON reports.
find_package(nlohmann_json 3 REQUIRED)

set(GAPSTIFF_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

add_subdirectory(adapters)
add_subdirectory(programs)
if(GAPSTIFF_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The README's main job: `cmake --workflow --preset main` builds and runs this target: the
# calibration of the model on the bundled data set generated from Table 2's DEM preset, with its
# Table-2-style report and picture (build/release/main-job-fit.svg).
if(TARGET gapstiff_calibrate)
  add_custom_target(main-job
    COMMAND gapstiff_calibrate "${GAPSTIFF_DATA_DIR}/dem-spherical.csv"
            --plot "${PROJECT_BINARY_DIR}/main-job-fit.svg"
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    COMMENT "gapstiff main job: calibrate the model on examples/data/dem-spherical.csv"
    VERBATIM USES_TERMINAL)
else()
  add_custom_target(main-job
    COMMAND gapstiff_evaluate --states "${GAPSTIFF_DATA_DIR}/table1-states.csv"
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    COMMENT "gapstiff main job (no calibration component): the model at Table 1's states"
    VERBATIM USES_TERMINAL)
endif()
