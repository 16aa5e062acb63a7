set_property(DIRECTORY PROPERTY LABELS io)
gapstiff_add_catch_test(io_tests
  SOURCES test_atomic_file.cpp test_csv.cpp test_format.cpp test_gnuplot.cpp test_output_set.cpp
          test_process.cpp test_read_file.cpp test_same_file.cpp
  LIBS gapstiff::core)
