# LAMMPS scene I/O tests (included by tests/dem/CMakeLists.txt).
gapstiff_add_catch_test(lammps_io_tests SOURCES test_lammps_io.cpp LIBS gapstiff::dem)
target_compile_definitions(lammps_io_tests PRIVATE
  GAPSTIFF_LAMMPS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# the cancellation hook on the packing LAMMPS wrote
gapstiff_add_catch_test(dem_cancel_tests SOURCES test_cancel.cpp LIBS gapstiff::dem
  PROPERTIES ENVIRONMENT OMP_NUM_THREADS=${GAPSTIFF_TEST_OMP_THREADS})
target_compile_definitions(dem_cancel_tests PRIVATE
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

# The executable (examples/programs/dem-probe, configured before the tests): exit code 2 on malformed data
# files; a LAMMPS-written packing probed with one command
if(TARGET gapstiff-dem-probe)
  set(_bad "${CMAKE_CURRENT_SOURCE_DIR}/data")
  foreach(f truncated wrong_count unknown_style triclinic missing_atoms)
    add_test(NAME dem_probe_exit2:${f}
             COMMAND sh -c "\"$0\" \"$1\" --no-probe; test $? -eq 2" $<TARGET_FILE:gapstiff-dem-probe> "${_bad}/${f}.data")
  endforeach()
  add_test(NAME dem_probe_exit2:nonperiodic
           COMMAND sh -c "\"$0\" \"$1\" --boundary-from \"$2\" --no-probe; test $? -eq 2"
                   $<TARGET_FILE:gapstiff-dem-probe> "${_bad}/good.data" "${_bad}/nonperiodic.in")
  # a packing written by LAMMPS (write_data after the exported script's relaxation, 160 spheres
  # at 10 kPa) probed with one command: the static probe's JSON carries K and the 6x6 tensor
  add_test(NAME dem_probe:static_lammps_packing
           COMMAND sh -c "\"$0\" \"$1\" --probe static --no-settle --json > dem_probe_static.json && grep -q '\"K_Pa\": [0-9]' dem_probe_static.json && grep -q '\"C_6x6_Pa\": \\[' dem_probe_static.json && grep -q '\"rattlers_removed\"' dem_probe_static.json"
                   $<TARGET_FILE:gapstiff-dem-probe> "${_bad}/lammps-written-160.data.gz")
  set_tests_properties(dem_probe:static_lammps_packing PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
  add_test(NAME dem_probe:good_state_json
           COMMAND sh -c "\"$0\" \"$1\" --no-probe --json | grep -q '\"N\": 3'" $<TARGET_FILE:gapstiff-dem-probe> "${_bad}/good.data")
endif()

# Checkpoints and data files refused by name before any memory or work is given to them.
gapstiff_add_catch_test(scene_file_tests SOURCES test_scene_files.cpp LIBS gapstiff::dem)
