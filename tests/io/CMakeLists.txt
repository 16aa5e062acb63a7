set_property(DIRECTORY PROPERTY LABELS io)
gapstiff_add_catch_test(io_tests
  SOURCES test_atomic_file.cpp test_csv.cpp test_format.cpp test_gnuplot.cpp test_output_set.cpp
          test_process.cpp test_read_file.cpp test_same_file.cpp test_state_table.cpp
          test_abaqus_card.cpp
  LIBS gapstiff::core)
# gzip inputs (zlib, which the DEM component links for its LAMMPS reader).
if(TARGET gapstiff::dem)
  gapstiff_add_catch_test(io_gzip_tests SOURCES test_gzip_file.cpp LIBS gapstiff::dem)
endif()
# Reading time linear in the header's width, bounded by the timeout (a quadratic reader takes
# minutes here; the linear one well under a second).
gapstiff_add_catch_test(io_wide_header_tests SOURCES test_wide_header.cpp LIBS gapstiff::core
  PROPERTIES TIMEOUT 30)
# Staging files removed on SIGINT/SIGTERM, a commit of several outputs all or none under a signal,
# lock files broken when their owner is gone.
gapstiff_add_catch_test(io_signal_tests SOURCES test_signal_cleanup.cpp test_file_lock.cpp
  test_option_number.cpp
  LIBS gapstiff::core PROPERTIES TIMEOUT 60)
