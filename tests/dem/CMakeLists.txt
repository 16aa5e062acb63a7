# DEM tests run one OpenMP thread each (CTest runs two tests at once on two cores; more threads
# oversubscribe the machine and slow everything by an order of magnitude).
gapstiff_add_catch_test(dem_tests
  SOURCES test_contact.cpp test_neighbors.cpp test_clump.cpp test_packing.cpp test_series.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)

# the static (contact-network) probe of issue 5; CHOLMOD through Eigen when SuiteSparse is found
gapstiff_add_catch_test(dem_static_probe_tests
  SOURCES test_static_probe.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
find_library(GAPSTIFF_CHOLMOD_LIBRARY cholmod)
find_path(GAPSTIFF_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
if(GAPSTIFF_CHOLMOD_LIBRARY AND GAPSTIFF_CHOLMOD_INCLUDE)
  target_compile_definitions(dem_static_probe_tests PRIVATE GAPSTIFF_HAVE_CHOLMOD=1)
  target_include_directories(dem_static_probe_tests PRIVATE ${GAPSTIFF_CHOLMOD_INCLUDE})
  target_link_libraries(dem_static_probe_tests PRIVATE ${GAPSTIFF_CHOLMOD_LIBRARY})
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../lammps/CMakeLists.txt)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../lammps ${CMAKE_CURRENT_BINARY_DIR}/lammps)
endif()
