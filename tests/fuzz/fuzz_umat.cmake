# The UMAT fuzz target: the UMAT source compiled into the fuzzer (instrumented).
add_executable(fuzz_umat fuzz_umat.cpp "${PROJECT_SOURCE_DIR}/examples/adapters/abaqus/umat.cpp")
target_include_directories(fuzz_umat PRIVATE "${PROJECT_SOURCE_DIR}/examples/adapters/abaqus")
target_link_libraries(fuzz_umat PRIVATE gapstiff::core)
target_compile_options(fuzz_umat PRIVATE ${fuzz_flags} -g)
target_link_options(fuzz_umat PRIVATE ${fuzz_flags})
set(work "${CMAKE_CURRENT_BINARY_DIR}/fuzz_umat-corpus")
add_test(NAME fuzz:fuzz_umat:prepare
  COMMAND ${CMAKE_COMMAND} -E copy_directory "${CMAKE_CURRENT_SOURCE_DIR}/corpus/umat" "${work}")
add_test(NAME fuzz:fuzz_umat
  COMMAND fuzz_umat -max_total_time=${GAPSTIFF_FUZZ_SECONDS} -print_final_stats=1
          -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz_umat- "${work}")
set_tests_properties(fuzz:fuzz_umat:prepare PROPERTIES FIXTURES_SETUP fuzz_umat_corpus LABELS fuzz)
set_tests_properties(fuzz:fuzz_umat PROPERTIES FIXTURES_REQUIRED fuzz_umat_corpus LABELS fuzz
                     TIMEOUT 600)
