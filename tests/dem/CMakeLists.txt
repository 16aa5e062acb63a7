set_property(DIRECTORY PROPERTY LABELS dem)
# DEM tests run one OpenMP thread each (CTest runs two tests at once on two cores; more threads
# oversubscribe the machine and slow everything by an order of magnitude). The thread-sanitizer
# preset runs them one at a time with two threads, so that every parallel loop runs parallel.
set(GAPSTIFF_TEST_OMP_THREADS 1 CACHE STRING "OpenMP threads of each DEM test")
gapstiff_add_catch_test(dem_tests
  SOURCES test_contact_law.cpp test_contact.cpp test_neighbors.cpp test_clump.cpp
          test_packing.cpp test_series.cpp test_linalg.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=${GAPSTIFF_TEST_OMP_THREADS})
# two threads stepping as one does (its own program: the thread-sanitizer preset builds it alone)
gapstiff_add_catch_test(dem_thread_tests
  SOURCES test_threads.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=${GAPSTIFF_TEST_OMP_THREADS})
# the bundled series CSV, whose header and rows the column table must reproduce
target_compile_definitions(dem_tests PRIVATE
  GAPSTIFF_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/examples/data")

# the static (contact-network) probe (CHOLMOD comes with gapstiff::dem where it was found)
find_package(Threads REQUIRED)
gapstiff_add_catch_test(dem_static_probe_tests
  SOURCES test_static_probe.cpp
  LIBS gapstiff::dem Threads::Threads
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=${GAPSTIFF_TEST_OMP_THREADS})

# the streamed force loop against the reference loop (on the packing LAMMPS wrote)
# (its two-thread cases ask for two threads themselves; passive waiting keeps them from spinning
# on a busy machine)
gapstiff_add_catch_test(dem_streamed_forces_tests
  SOURCES test_streamed_forces.cpp
  LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
target_compile_definitions(dem_streamed_forces_tests PRIVATE
  GAPSTIFF_LAMMPS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

include(lammps.cmake)
