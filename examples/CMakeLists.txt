# Command-line programs; each is installed as gapstiff-<name>.
foreach(example evaluate calibrate dem-series umat speed-vs-error dem-probe)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${example}/CMakeLists.txt")
    add_subdirectory(${example})
  endif()
endforeach()

# The README's main job: `cmake --workflow --preset main` builds and runs this target: the
# calibration of the model on the bundled data set generated from Table 2's DEM preset, with its
# Table-2-style report and picture (build/release/main-job-fit.svg).
set(GAPSTIFF_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TARGET gapstiff_calibrate)
  add_custom_target(main-job
    COMMAND gapstiff_calibrate "${GAPSTIFF_DATA}/dem-spherical.csv"
            --plot "${PROJECT_BINARY_DIR}/main-job-fit.svg"
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    COMMENT "gapstiff main job: calibrate the model on examples/data/dem-spherical.csv"
    VERBATIM USES_TERMINAL)
else()
  add_custom_target(main-job
    COMMAND gapstiff_evaluate --states "${GAPSTIFF_DATA}/table1-states.csv"
    WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
    COMMENT "gapstiff main job (no calibration component): the model at Table 1's states"
    VERBATIM USES_TERMINAL)
endif()
