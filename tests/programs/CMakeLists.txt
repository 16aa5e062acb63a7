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
set_tests_properties(evaluate:refuses-unknown-column PROPERTIES LABELS "programs;reliability")
gapstiff_expect_refusal(evaluate:refuses-nan-option "--e: error: 'nan' is not a finite number"
  ${evaluate} --e nan --psi-a 0.2 --sigma3-kPa 100)
set_tests_properties(evaluate:refuses-nan-option PROPERTIES LABELS "programs;reliability")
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
    LIBS gapstiff::core nlohmann_json::nlohmann_json PROPERTIES LABELS "programs;cli"
    TIMEOUT 300)
  target_compile_definitions(program_output_tests PRIVATE
    GAPSTIFF_CALIBRATE="$<TARGET_FILE:gapstiff_calibrate>"
    GAPSTIFF_UMAT_DRIVER="$<TARGET_FILE:gapstiff_umat_driver>"
    GAPSTIFF_SPEED_VS_ERROR="$<TARGET_FILE:gapstiff_speed_vs_error>"
    GAPSTIFF_EXAMPLES_DATA="${PROJECT_SOURCE_DIR}/examples/data")
  add_dependencies(program_output_tests gapstiff_calibrate gapstiff_umat_driver
                   gapstiff_speed_vs_error)
endif()

# The reliability checks of the DEM programs as a user runs them (check_program.cmake: exit
# code, one line on stderr, nothing on stdout, inputs byte for byte as they were, no output and
# no temporary file left). Each names what it guards against.
if(TARGET gapstiff-dem-probe AND TARGET gapstiff-dem-series)
  set(probe $<TARGET_FILE:gapstiff-dem-probe>)
  set(series $<TARGET_FILE:gapstiff-dem-series>)
  set(pdata "${CMAKE_CURRENT_SOURCE_DIR}/data")
  set(ddata "${PROJECT_SOURCE_DIR}/tests/dem/data")
  # gapstiff_check_program(<name> <exe> <TIMEOUT s> [VAR=VALUE...]): check_program.cmake.
  function(gapstiff_check_program name exe)
    set(defs "")
    foreach(d IN LISTS ARGN)
      list(APPEND defs "-D${d}")
    endforeach()
    add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DEXE=${exe}
             -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/reliability/${name} ${defs}
             -P "${CMAKE_CURRENT_SOURCE_DIR}/check_program.cmake")
    set_tests_properties(${name} PROPERTIES LABELS "programs;dem;reliability" TIMEOUT 120)
  endfunction()
  # A packing whose every type is mapped to coarse has no fines: refused, not an abort.
  gapstiff_check_program(dem_probe:refuses-no-fines ${probe}
    "COPY=${ddata}/lammps-written-160.data.gz>p.data.gz" "ARGS=p.data.gz|--type-map|1:coarse"
    RC=2 ONE_LINE=ON "STDERR_REGEX=p.data.gz: error: no fines: all 160 bodies are coarse")
  # Probe steps 0 (an empty curve) and -1 (2^64 - 1 steps): refused by name.
  gapstiff_check_program(dem_probe:refuses-zero-probe-steps ${probe}
    "COPY=${ddata}/good.data>g.data" "ARGS=g.data|--probe|dynamic|--probe-steps|0" RC=2 ONE_LINE=ON
    "STDERR_REGEX=--probe-steps: error: '0' is out of range \\(allowed: a whole number from 1 to 100000000\\)")
  gapstiff_check_program(dem_probe:refuses-negative-probe-steps ${probe}
    "COPY=${ddata}/good.data>g.data" "ARGS=g.data|--probe|dynamic|--probe-steps|-1" RC=2 ONE_LINE=ON
    "STDERR_REGEX=--probe-steps: error: '-1' is not a whole number")
  # --export onto the input: refused, the input byte for byte as it was.
  gapstiff_check_program(dem_probe:refuses-export-over-input ${probe}
    "COPY=${ddata}/good.data>scene.data" "ARGS=scene.data|--no-probe|--export|scene" RC=2
    ONE_LINE=ON UNCHANGED=scene.data ABSENT=scene.in
    "STDERR_REGEX=--export \\(its data file\\): error: 'scene.data' is the same file as the input")
  # A scene without a load-bearing network: refused, not G = 0; its export is not written.
  gapstiff_check_program(dem_probe:refuses-no-network ${probe}
    "COPY=${pdata}/two-spheres.data>two.data" "ARGS=two.data|--no-settle|--export|out" RC=2
    ONE_LINE=ON "ABSENT=out.data|out.in" "STDERR_REGEX=two.data: error: no load-bearing contact network")
  # ... also when it would be settled first (before any step: not a cell compressed until the
  # neighbour list refuses it)
  gapstiff_check_program(dem_probe:refuses-no-network-before-settling ${probe}
    "COPY=${pdata}/two-spheres.data>two.data" "ARGS=two.data" RC=2
    ONE_LINE=ON "STDERR_REGEX=two.data: error: no load-bearing contact network")
  gapstiff_check_program(dem_probe:refuses-zero-probe-strain ${probe}
    "COPY=${pdata}/two-spheres.data>two.data" "ARGS=two.data|--probe|dynamic|--probe-strain|0"
    RC=2 ONE_LINE=ON "STDERR_REGEX=--probe-strain: error: '0' is out of range \\(allowed: a number in \\(0, 0.01\\]\\)")
  # 20 spheres in a 10 m box: refused before the cell grid takes gigabytes.
  gapstiff_check_program(dem_probe:refuses-oversized-grid ${probe}
    "COPY=${pdata}/sparse-box.data>sparse.data" "ARGS=sparse.data|--no-probe" RC=2 ONE_LINE=ON
    "STDERR_REGEX=sparse.data: error: the box \\(10 x 10 x 10 m\\) holds 1.074e\\+09 neighbour-grid cells")
  # Damaged checkpoints (sealed with a correct checksum): refused by name, not a crash.
  gapstiff_check_program(dem_probe:refuses-checkpoint-body-index ${probe}
    "COPY=${pdata}/bad-body-index.ckpt>c.ckpt" "ARGS=c.ckpt|--no-probe" RC=2 ONE_LINE=ON
    "STDERR_REGEX=c.ckpt: error: checkpoint: sphere 1 belongs to body 99 of 3")
  gapstiff_check_program(dem_probe:refuses-checkpoint-flag ${probe}
    "COPY=${pdata}/bad-flag.ckpt>c.ckpt" "ARGS=c.ckpt|--no-probe" RC=2 ONE_LINE=ON
    "STDERR_REGEX=c.ckpt: error: checkpoint flag at byte 747 is 7 \\(allowed: 0 or 1\\)")
  gapstiff_check_program(dem_probe:refuses-checkpoint-nan ${probe}
    "COPY=${pdata}/nan-position.ckpt>c.ckpt" "ARGS=c.ckpt|--no-probe" RC=2 ONE_LINE=ON
    "STDERR_REGEX=c.ckpt: error: checkpoint: a body value is not finite")
  # Numbers of options: NaN, trailing characters, out of range; one line, exit 2 (not 105).
  gapstiff_check_program(dem_probe:refuses-nan-option ${probe}
    "COPY=${ddata}/good.data>g.data" "ARGS=g.data|--friction|nan" RC=2 ONE_LINE=ON
    "STDERR_REGEX=^gapstiff-dem-probe: --friction: error: 'nan' is not a finite number")
  gapstiff_check_program(dem_probe:refuses-missing-file ${probe} "ARGS=nothing.data" RC=2
    ONE_LINE=ON "STDERR_REGEX=^gapstiff-dem-probe: nothing.data: error: cannot open file for reading")
  gapstiff_check_program(dem_series:refuses-trailing-garbage ${series}
    "ARGS=--fines|2000x" RC=2 ONE_LINE=ON
    "STDERR_REGEX=^gapstiff-dem-series: --fines: error: '2000x' is not a whole number")
  gapstiff_check_program(dem_series:refuses-nan-strain ${series}
    "ARGS=--probe-strain|NaN" RC=2 ONE_LINE=ON
    "STDERR_REGEX=^gapstiff-dem-series: --probe-strain: error: 'NaN' is not a finite number")
  gapstiff_check_program(dem_series:refuses-huge-number ${series}
    "ARGS=--density-scale|1e309" RC=2 ONE_LINE=ON
    "STDERR_REGEX=--density-scale: error: '1e309' is out of the range of a double")
  gapstiff_check_program(dem_series:refuses-unknown-option ${series} "ARGS=--fine|50" RC=2
    ONE_LINE=ON "STDERR_REGEX=^gapstiff-dem-series: .*--fine")
  # A merge that finds nothing leaves the previous result byte for byte.
  gapstiff_check_program(dem_series:merge-of-nothing-keeps-result ${series}
    "COPY=${PROJECT_SOURCE_DIR}/examples/data/dem-quick.csv>good.csv"
    "ARGS=--out|good.csv|--parts|WRONG|--merge" RC=2 ONE_LINE=ON UNCHANGED=good.csv
    "STDERR_REGEX=WRONG: error: holds none of the 16 selected cases' part files")
  # A part file with a truncated row and binary lines: refused by file:line, nothing merged.
  gapstiff_check_program(dem_series:refuses-truncated-part ${series}
    "COPY=${PROJECT_SOURCE_DIR}/examples/data/dem-quick.csv>good.csv|${pdata}/parts-truncated/S1-psi0.0.csv>parts/S1-psi0.0.csv"
    "ARGS=--out|good.csv|--parts|parts|--cases|S1-psi0.0|--merge" RC=2 ONE_LINE=ON
    UNCHANGED=good.csv "STDERR_REGEX=S1-psi0.0.csv:5:[0-9]+: error: expected 46 fields \\(as in the header\\), found [0-9]+")
  # SIGINT (the lock removed) or SIGKILL (the lock left, its owner gone) 2 s into a series run
  # that prepares its matrix: the same command again completes instead of waiting forever.
  # Their matrix takes several seconds, so the signal comes while it is prepared: 1,000 fines, or
  # 300 in the sanitized build (several times slower).
  if(GAPSTIFF_SANITIZED)
    set(interrupted_fines 300)
  else()
    set(interrupted_fines 1000)
  endif()
  find_program(GAPSTIFF_TIMEOUT_PROGRAM timeout)
  if(GAPSTIFF_TIMEOUT_PROGRAM)
    foreach(sig INT KILL)
      add_test(NAME dem_series:rerun-after-sig${sig}
               COMMAND ${CMAKE_COMMAND} -DEXE=${series} -DSIGNAL=${sig} -DDELAY=2 -DTIMEOUT=300
                       "-DARGS=--fines|${interrupted_fines}|--cases|S1-psi0.0|--probe|static|--out|o.csv" -DOUT=o.csv
                       -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/reliability/rerun-${sig}
                       -P "${CMAKE_CURRENT_SOURCE_DIR}/check_interrupted_series.cmake")
      set_tests_properties(dem_series:rerun-after-sig${sig} PROPERTIES
        LABELS "programs;dem;reliability" TIMEOUT 400 ENVIRONMENT OMP_NUM_THREADS=1)
    endforeach()
  endif()
endif()

# Option numbers in the other programs: NaN, trailing characters and fractional counts refused
# in one line naming the option, exit code 2.
if(TARGET gapstiff_calibrate)
  set(calibrate_exe $<TARGET_FILE:gapstiff_calibrate>)
  gapstiff_expect_refusal(calibrate:refuses-nan-density
    "^gapstiff-calibrate: --rho-f: error: 'nan' is not a finite number \\(allowed: a number > 0\\)"
    ${calibrate_exe} "${data}/ruan-et-al.csv" --rho-f nan)
  gapstiff_expect_refusal(calibrate:refuses-trailing-garbage
    "^gapstiff-calibrate: --rho-f: error: '2650x' is not a number \\(allowed: a number > 0\\)"
    ${calibrate_exe} "${data}/ruan-et-al.csv" --rho-f 2650x)
  gapstiff_expect_refusal(calibrate:refuses-fractional-count
    "^gapstiff-calibrate: --max-iterations: error: '1e3' is not a whole number"
    ${calibrate_exe} "${data}/ruan-et-al.csv" --max-iterations 1e3)
  foreach(t refuses-nan-density refuses-trailing-garbage refuses-fractional-count)
    set_tests_properties(calibrate:${t} PROPERTIES LABELS "programs;reliability")
  endforeach()
endif()
if(TARGET gapstiff_umat_driver)
  gapstiff_expect_refusal(umat_driver:refuses-nan-option
    "^gapstiff-umat-driver: --psi-a: error: 'nan' is not a finite number \\(allowed: a number in \\[0, 1\\)\\)"
    $<TARGET_FILE:gapstiff_umat_driver> --psi-a nan --no-plot)
  set_tests_properties(umat_driver:refuses-nan-option PROPERTIES LABELS "programs;reliability")
endif()
# From a fit to predictions: the fit file of gapstiff-calibrate --json read by gapstiff-evaluate
# and gapstiff-umat-driver (seconds).
if(TARGET gapstiff_calibrate AND TARGET gapstiff_umat_driver)
  find_package(nlohmann_json 3 REQUIRED)
  gapstiff_add_catch_test(fit_flow_tests SOURCES test_fit_flow.cpp
    LIBS gapstiff::core nlohmann_json::nlohmann_json PROPERTIES LABELS programs TIMEOUT 120)
  target_compile_definitions(fit_flow_tests PRIVATE
    GAPSTIFF_CALIBRATE="$<TARGET_FILE:gapstiff_calibrate>"
    GAPSTIFF_EVALUATE="$<TARGET_FILE:gapstiff_evaluate>"
    GAPSTIFF_UMAT_DRIVER="$<TARGET_FILE:gapstiff_umat_driver>"
    GAPSTIFF_EXAMPLES_DATA="${PROJECT_SOURCE_DIR}/examples/data")
  add_dependencies(fit_flow_tests gapstiff_calibrate gapstiff_evaluate gapstiff_umat_driver)
endif()
