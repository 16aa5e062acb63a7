set_property(DIRECTORY PROPERTY LABELS programs)
# The example programs as a user runs them: the main job on bundled data, and bad input.
set(evaluate $<TARGET_FILE:gapstiff_evaluate>)
set(data "${PROJECT_SOURCE_DIR}/examples/data")
find_program(GAPSTIFF_GNUPLOT_PROGRAM gnuplot)
add_test(NAME evaluate:table1 COMMAND ${evaluate} --states "${data}/table1-states.csv")
set_tests_properties(evaluate:table1 PROPERTIES
  PASS_REGULAR_EXPRESSION "Series-3 psi=51.9% +dem-natural +0.5190 +100.0 +0.4600 +0.9563 +0.3555")
add_test(NAME evaluate:one-state COMMAND ${evaluate} --preset ruan-et-al --e 0.7 --psi-a 0.3
         --sigma3-kPa 200 --csv)
set_tests_properties(evaluate:one-state PROPERTIES PASS_REGULAR_EXPRESSION "^label,preset,psi_a")

# gapstiff_expect_refusal(<name> <regex> <command...>): exits 2 with the message on stderr.
function(gapstiff_expect_refusal name regex)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DREGEX=${regex}
           -P "${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake" -- ${ARGN})
endfunction()
gapstiff_expect_refusal(evaluate:refuses-aggregate-sustained "phi_a = 0.75 is aggregate-sustained"
  ${evaluate} --e 0.2 --psi-a 0.9 --sigma3-kPa 100)
gapstiff_expect_refusal(evaluate:refuses-tension "sigma3 = -100000 is out of range"
  ${evaluate} --e 0.5 --psi-a 0.2 --sigma3-kPa -100)
gapstiff_expect_refusal(evaluate:refuses-unknown-preset "unknown preset 'nope'"
  ${evaluate} --preset nope --e 0.5 --psi-a 0.2 --sigma3-kPa 100)
gapstiff_expect_refusal(evaluate:refuses-missing-file "no-such-file.csv: error: cannot open"
  ${evaluate} --states no-such-file.csv)
gapstiff_expect_refusal(evaluate:refuses-bad-cell "bad-cell.csv:3:5: error: column 'psi_a': not a number: \"x\""
  ${evaluate} --states "${CMAKE_CURRENT_SOURCE_DIR}/data/bad-cell.csv")
gapstiff_expect_refusal(evaluate:refuses-missing-column "missing required column 'psi_a'"
  ${evaluate} --states "${CMAKE_CURRENT_SOURCE_DIR}/data/missing-column.csv")
# A column the states table does not know (a typo of mu_sigma) is refused by name, not ignored.
gapstiff_expect_refusal(evaluate:refuses-unknown-column
  "typo-column.csv:1:20: error: unknown column 'mu_sigm' \\(known: e, psi_a, sigma3_Pa"
  ${evaluate} --states "${CMAKE_CURRENT_SOURCE_DIR}/data/typo-column.csv")
# A gapstiff-dem-series file is a table of states as it is: its inputs read, its other columns
# known and not read (row 4: the first state of S1-psi8.1, psi_a 0.0927, e 0.5715 at 50 kPa).
add_test(NAME evaluate:dem-series-states COMMAND ${evaluate} --states "${data}/dem-quick.csv")
set_tests_properties(evaluate:dem-series-states PROPERTIES
  PASS_REGULAR_EXPRESSION "row 4 +dem-spherical +0.0927 +50.0 +0.5715")
gapstiff_expect_refusal(evaluate:refuses-incomplete-state "one state needs --e, --psi-a and --sigma3-kPa"
  ${evaluate} --e 0.5)

# gapstiff_picture_test(<name> <exe> <args|...> <picture> <table> <block regex> <mode>): the
# picture's data are the rows of the table (check_picture.cmake), drawn where gnuplot is found
# (<name>); without gnuplot on the PATH the data and script are written and the user is told
# (<name>-without-gnuplot).
function(gapstiff_picture_test name exe args picture table block mode)
  foreach(no_gnuplot IN ITEMS OFF ON)
    if(no_gnuplot)
      set(suffix "-without-gnuplot")
    elseif(GAPSTIFF_GNUPLOT_PROGRAM)
      set(suffix "")
    else()
      continue()
    endif()
    string(REGEX REPLACE "[^A-Za-z0-9_-]" "_" dir "${name}${suffix}")
    add_test(NAME ${name}${suffix}
             COMMAND ${CMAKE_COMMAND} -DEXE=${exe} "-DARGS=${args}"
                     -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/pictures/${dir}
                     -DPICTURE=${picture} -DTABLE=${table} "-DBLOCK=${block}" -DMODE=${mode}
                     -DNO_GNUPLOT=${no_gnuplot}
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/check_picture.cmake")
    set_tests_properties(${name}${suffix} PROPERTIES LABELS "cli" TIMEOUT 60)
  endforeach()
endfunction()

# gapstiff-speed-vs-error with tiny settings: the CSV has every calibration method with a finite
# error against the generating truth (a few seconds); bad options refused.
if(TARGET gapstiff_speed_vs_error)
  set(speed $<TARGET_FILE:gapstiff_speed_vs_error>)
  add_test(NAME speed_vs_error:calibration-csv
           COMMAND ${CMAKE_COMMAND} -DEXE=${speed}
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/speed-vs-error/csv
                   -DCLEAN_BOUND=0.05 -DBOUND=0.2
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/check_speed_vs_error.cmake")
  set_tests_properties(speed_vs_error:calibration-csv PROPERTIES LABELS "cli" TIMEOUT 60)
  # The pictures: their data are the rows of the CSV.
  gapstiff_picture_test(speed_vs_error:plot-rows ${speed}
    "--sections|calibration|--repeats|1|--cal-rows|30|--csv|out.csv|--plot|sve.svg"
    sve.svg out.csv "P[0-9]+" speed)
  set(_rev_csv "${PROJECT_SOURCE_DIR}/examples/bench/speed-vs-error/rev-size.csv")
  gapstiff_picture_test(speed_vs_error:rev-plot-rows ${speed}
    "--from-csv|${_rev_csv}|--rev-plot|rev.svg" rev.svg ${_rev_csv} R rev)
  gapstiff_expect_refusal(speed_vs_error:refuses-plot-format
    "--plot: error: 'out.pdf': unknown picture format \\(use a .svg or .png file name\\)"
    ${speed} --sections calibration --cal-rows 30 --plot out.pdf)
  gapstiff_expect_refusal(speed_vs_error:refuses-unknown-section
    "--sections: error: unknown section 'fe' in 'model,fe' \\(allowed: a comma-separated list of model, calibration, dem\\)"
    ${speed} --sections model,fe)
  foreach(t refuses-plot-format refuses-unknown-section)
    set_tests_properties(speed_vs_error:${t} PROPERTIES LABELS "cli")
  endforeach()
endif()

# gapstiff-dem-series --plot: the picture of the bundled quick series, its data the CSV's rows,
# with gnuplot and without it on the PATH.
if(TARGET gapstiff-dem-series)
  gapstiff_picture_test(dem_series:plot-rows $<TARGET_FILE:gapstiff-dem-series>
    "--from-csv|${data}/dem-quick.csv|--plot|quick.svg" quick.svg ${data}/dem-quick.csv D series)
  gapstiff_expect_refusal(dem_series:refuses-plot-format
    "--plot: error: 'out.pdf': unknown picture format"
    $<TARGET_FILE:gapstiff-dem-series> --from-csv ${data}/dem-quick.csv --plot out.pdf)
  gapstiff_expect_refusal(dem_series:refuses-from-csv-without-plot
    "--from-csv: error: needs --plot FILE.svg"
    $<TARGET_FILE:gapstiff-dem-series> --from-csv ${data}/dem-quick.csv)
endif()

# The programs' outputs (injection, awkward paths, an output that is an input, --compare's
# outputs): a Catch2 test that runs them through the library's argument-vector spawn.
if(TARGET gapstiff_calibrate AND TARGET gapstiff_umat_driver AND TARGET gapstiff_speed_vs_error)
  find_package(nlohmann_json 3 REQUIRED)
  gapstiff_add_catch_test(program_output_tests SOURCES test_outputs.cpp
    LIBS gapstiff::core nlohmann_json::nlohmann_json PROPERTIES LABELS "programs;cli" TIMEOUT 300)
  target_compile_definitions(program_output_tests PRIVATE
    GAPSTIFF_CALIBRATE="$<TARGET_FILE:gapstiff_calibrate>"
    GAPSTIFF_UMAT_DRIVER="$<TARGET_FILE:gapstiff_umat_driver>"
    GAPSTIFF_SPEED_VS_ERROR="$<TARGET_FILE:gapstiff_speed_vs_error>"
    GAPSTIFF_EXAMPLES_DATA="${PROJECT_SOURCE_DIR}/examples/data")
  add_dependencies(program_output_tests gapstiff_calibrate gapstiff_umat_driver
                   gapstiff_speed_vs_error)
endif()
