# Included by tests/fuzz/CMakeLists.txt: the calibration CSV reader (Ceres-free header).
gapstiff_add_fuzzer(fuzz_calibration_csv calibration gapstiff::core)
