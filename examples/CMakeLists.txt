# Command-line programs; each is installed as gapstiff-<name>.
foreach(example evaluate calibrate dem-series umat speed-vs-error dem-probe)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${example}/CMakeLists.txt")
    add_subdirectory(${example})
  endif()
endforeach()
