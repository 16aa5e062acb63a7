# LAMMPS scene I/O tests (issue 9). Registered from tests/dem/CMakeLists.txt.
gapstiff_add_catch_test(lammps_io_tests SOURCES test_lammps_io.cpp LIBS gapstiff::dem)
target_compile_definitions(lammps_io_tests PRIVATE
  GAPSTIFF_LAMMPS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Tests against the real LAMMPS (Debian package `lammps`, binary lmp): only where it is installed.
find_program(GAPSTIFF_LMP NAMES lmp lmp_serial lmp_mpi)
if(GAPSTIFF_LMP)
  message(STATUS "gapstiff: LAMMPS found (${GAPSTIFF_LMP}): LAMMPS comparison tests enabled")
  gapstiff_add_catch_test(lammps_run_tests SOURCES test_lammps_run.cpp LIBS gapstiff::dem)
  target_compile_definitions(lammps_run_tests PRIVATE GAPSTIFF_LMP="${GAPSTIFF_LMP}")
else()
  message(STATUS "gapstiff: LAMMPS (lmp) not found: LAMMPS comparison tests are skipped "
                 "(Debian: apt-get install lammps)")
  add_test(NAME lammps_run_tests:skipped
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: LAMMPS (lmp) not installed; apt-get install lammps")
  # the echo succeeds; SKIP_REGULAR_EXPRESSION turns it into a skip ctest reports as such
  set_tests_properties(lammps_run_tests:skipped PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()
