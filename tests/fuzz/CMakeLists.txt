# libFuzzer targets (clang: -fsanitize=fuzzer,address,undefined). Each is a CTest test labelled
# "fuzz" that runs for GAPSTIFF_FUZZ_SECONDS on a copy of its committed seed corpus and fails on
# any finding (crash, sanitizer report, abort). A crash input found once belongs in the corpus.
# The environment's GAPSTIFF_FUZZ_SECONDS, when set, wins over the cached value (.ci/run sets it).
set(GAPSTIFF_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in the test suite")
if(DEFINED ENV{GAPSTIFF_FUZZ_SECONDS})
  set(GAPSTIFF_FUZZ_SECONDS "$ENV{GAPSTIFF_FUZZ_SECONDS}" CACHE STRING
      "Seconds each fuzz target runs in the test suite" FORCE)
endif()
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

# gapstiff_add_fuzzer(<name> <corpus> <libs...>)
function(gapstiff_add_fuzzer name corpus)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${fuzz_flags} -g)
  target_link_options(${name} PRIVATE ${fuzz_flags})
  set(work "${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus")
  add_test(NAME fuzz:${name}:prepare
    COMMAND ${CMAKE_COMMAND} -E copy_directory "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}" "${work}")
  add_test(NAME fuzz:${name}
    COMMAND ${name} -max_total_time=${GAPSTIFF_FUZZ_SECONDS} -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}- "${work}")
  set_tests_properties(fuzz:${name}:prepare PROPERTIES FIXTURES_SETUP ${name}_corpus LABELS fuzz)
  set_tests_properties(fuzz:${name} PROPERTIES FIXTURES_REQUIRED ${name}_corpus LABELS fuzz
                       TIMEOUT 600)
endfunction()

gapstiff_add_fuzzer(fuzz_model model gapstiff::core)
gapstiff_add_fuzzer(fuzz_csv csv gapstiff::core)
foreach(extra calibration umat dem)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${extra}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${extra}.cmake")
  endif()
endforeach()
