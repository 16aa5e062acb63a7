# gapstiff-bench-fe: ns per Gauss-point update, scalar and batched, against linear elasticity
# (built, run by hand).
add_executable(gapstiff_bench_fe main.cpp)
set_target_properties(gapstiff_bench_fe PROPERTIES OUTPUT_NAME gapstiff-bench-fe)
target_link_libraries(gapstiff_bench_fe PRIVATE gapstiff::core)
if(TARGET gapstiff_umat)
  target_link_libraries(gapstiff_bench_fe PRIVATE gapstiff_umat)
  target_compile_definitions(gapstiff_bench_fe PRIVATE GAPSTIFF_HAVE_UMAT=1)
endif()
gapstiff_set_warnings(gapstiff_bench_fe)
