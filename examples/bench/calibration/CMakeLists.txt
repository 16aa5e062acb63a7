# bench-calibration: the fits' speed (built, run by hand).
add_executable(gapstiff_bench_calibration main.cpp)
set_target_properties(gapstiff_bench_calibration PROPERTIES OUTPUT_NAME gapstiff-bench-calibration)
target_link_libraries(gapstiff_bench_calibration PRIVATE gapstiff::calibration)
gapstiff_set_warnings(gapstiff_bench_calibration)
