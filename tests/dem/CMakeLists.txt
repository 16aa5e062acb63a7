gapstiff_add_catch_test(dem_tests
  SOURCES test_contact.cpp test_neighbors.cpp test_clump.cpp test_packing.cpp test_series.cpp
  LIBS gapstiff::dem)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../lammps/CMakeLists.txt)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../lammps ${CMAKE_CURRENT_BINARY_DIR}/lammps)
endif()
