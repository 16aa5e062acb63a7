set_property(DIRECTORY PROPERTY LABELS dem)
# DEM tests run one OpenMP thread each (CTest runs two tests at once on two cores; more threads
# oversubscribe the machine and slow everything by an order of magnitude).
gapstiff_add_catch_test(dem_tests
  SOURCES test_contact.cpp test_neighbors.cpp test_clump.cpp test_packing.cpp test_series.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)

find_package(Threads REQUIRED)
gapstiff_add_catch_test(dem_static_probe_tests
  SOURCES test_static_probe.cpp
  LIBS gapstiff::dem Threads::Threads
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)

include(lammps.cmake)
