set_property(DIRECTORY PROPERTY LABELS io)
gapstiff_add_catch_test(io_tests SOURCES test_atomic_file.cpp test_csv.cpp LIBS gapstiff::core)
