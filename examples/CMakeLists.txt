# Command-line programs; each is installed as gapstiff-<name>.
foreach(example evaluate calibrate dem-series umat speed-vs-error dem-probe)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${example}/CMakeLists.txt")
    add_subdirectory(${example})
  endif()
endforeach()

# The README's main job: `cmake --workflow --preset main` builds and runs this target.
set(GAPSTIFF_DATA "${CMAKE_CURRENT_SOURCE_DIR}/data")
add_custom_target(main-job
  COMMAND gapstiff_evaluate --states "${GAPSTIFF_DATA}/table1-states.csv"
  WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
  COMMENT "gapstiff main job: the model at the paper's Table 1 states"
  VERBATIM USES_TERMINAL)
