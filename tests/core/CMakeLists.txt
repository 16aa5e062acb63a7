find_package(Ceres 2.1 QUIET)  # for the ceres::Jet tests (header-only use)
gapstiff_add_catch_test(core_tests
  SOURCES test_phase.cpp
  LIBS gapstiff::core)
