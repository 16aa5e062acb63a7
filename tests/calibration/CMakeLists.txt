set_property(DIRECTORY PROPERTY LABELS calibration)
# Calibration tests: the CSV reader (with a fuzz), the fits against the generating truth, and the
# command line (exit codes, one-line errors, no partial outputs).
find_package(nlohmann_json 3 REQUIRED)

gapstiff_add_catch_test(calibration_reader_tests
  SOURCES test_reader.cpp test_lab_columns.cpp
  LIBS gapstiff::calibration
  PROPERTIES LABELS calibration)
gapstiff_add_catch_test(calibration_fit_tests
  SOURCES test_fit.cpp test_compare.cpp test_groups.cpp test_residual_statistics.cpp
          test_fit_file.cpp test_prediction.cpp
  LIBS gapstiff::calibration nlohmann_json::nlohmann_json
  PROPERTIES LABELS calibration)
target_compile_definitions(calibration_fit_tests PRIVATE
  GAPSTIFF_EXAMPLES_DATA="${PROJECT_SOURCE_DIR}/examples/data")


if(TARGET gapstiff_calibrate)
  set(_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
  set(_bundled "${PROJECT_SOURCE_DIR}/examples/data")
  set(_outs "--json|out.json|--residuals|res.csv|--plot|fit.svg")
  set(_all_outs "out.json|res.csv|fit.svg|fit.svg.gp")
  # gapstiff_cli_case(<name> RC <code> ARGS <a|b|c> [REGEX <re>] [ONE_LINE] [ABSENT ..] [PRESENT ..] [GNUPLOT ..])
  function(gapstiff_cli_case name)
    cmake_parse_arguments(C "ONE_LINE;QUIET" "RC;ARGS;REGEX;STDOUT;ABSENT;PRESENT;GNUPLOT" ""
                          ${ARGN})
    set(defs -DEXE=$<TARGET_FILE:gapstiff_calibrate> "-DARGS=${C_ARGS}" -DRC=${C_RC}
             "-DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/cli/${name}" "-DABSENT=${C_ABSENT}"
             "-DPRESENT=${C_PRESENT}" -DONE_LINE=${C_ONE_LINE} -DQUIET=${C_QUIET})
    if(C_REGEX)
      list(APPEND defs "-DSTDERR_REGEX=${C_REGEX}")
    endif()
    if(C_STDOUT)
      list(APPEND defs "-DSTDOUT_REGEX=${C_STDOUT}")
    endif()
    if(C_GNUPLOT)
      list(APPEND defs "-DGNUPLOT=${C_GNUPLOT}")
    endif()
    add_test(NAME calibrate_cli:${name}
             COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
    set_tests_properties(calibrate_cli:${name} PROPERTIES LABELS "calibration;cli")
  endfunction()

  # The bundled data are what the committed generator makes from the recorded seed.
  if(TARGET gapstiff_generate_data)
    foreach(key dem-spherical dem-natural gonzalez-hurtado-newson ruan-et-al)
      add_test(NAME calibrate_data:generate:${key}
               COMMAND gapstiff_generate_data --preset ${key} --seed 20261213 --noise 0.03
                       --out ${CMAKE_CURRENT_BINARY_DIR}/regenerated-${key}.csv)
      add_test(NAME calibrate_data:reproducible:${key}
               COMMAND ${CMAKE_COMMAND} -E compare_files
                       ${CMAKE_CURRENT_BINARY_DIR}/regenerated-${key}.csv ${_bundled}/${key}.csv)
      set_tests_properties(calibrate_data:generate:${key} PROPERTIES
                           FIXTURES_SETUP regenerated_${key} LABELS "calibration")
      set_tests_properties(calibrate_data:reproducible:${key} PROPERTIES
                           FIXTURES_REQUIRED regenerated_${key} LABELS "calibration")
    endforeach()
  endif()
  # Success: report, JSON, residuals, picture and its script.
  gapstiff_cli_case(bundled-dem-spherical RC 0 ARGS "${_bundled}/dem-spherical.csv|${_outs}"
                    PRESENT "${_all_outs}")
  # Real data, a fit per material: report, JSON, residuals, one faceted picture; a comparison per
  # material; a group column that is not there.
  gapstiff_cli_case(groups-clean-sands RC 0
                    ARGS "${_bundled}/clean-sands.csv|--group-by|material|${_outs}"
                    PRESENT "${_all_outs}")
  gapstiff_cli_case(groups-compare RC 0
                    ARGS "${_bundled}/clean-sands.csv|--group-by|material|--compare|--json|out.json"
                    PRESENT "out.json")
  gapstiff_cli_case(groups-missing-column RC 2
                    ARGS "${_bundled}/dem-spherical.csv|--group-by|material|${_outs}"
                    REGEX "the group column 'material' is not in the header" ONE_LINE
                    ABSENT "${_all_outs}")
  gapstiff_cli_case(bundled-png RC 0 ARGS "${_bundled}/gonzalez-hurtado-newson.csv|--plot|fit.png|--stage|joint|--loss|huber"
                    PRESENT "fit.png|fit.png.gp")
  # A gapstiff-dem-series CSV: only the selected columns are read (the DEM kernel's own data).
  gapstiff_cli_case(dem-series-columns RC 0
                    ARGS "${_bundled}/dem-quick.csv|--columns|e,psi_a,sigma3_kPa,G_MPa,mu_sigma|--preset|dem-spherical|--json|out.json"
                    PRESENT "out.json")
  # ... and read as it is, with no column selection.
  gapstiff_cli_case(dem-series-no-columns RC 0
                    ARGS "${_bundled}/dem-quick.csv|--preset|dem-spherical|--json|out.json"
                    PRESENT "out.json")
  gapstiff_cli_case(dem-series-unknown-column RC 2 ONE_LINE
                    ARGS "${_bundled}/dem-quick.csv|--columns|e,psi_a,sigma3_kPa,G_kPa"
                    REGEX "column 'G_kPa' \\(asked for by the column selection\\) is not in the header"
                    ABSENT "out.json")
  # No gnuplot: the script (with the data) is written, the picture is not, and the user is told.
  gapstiff_cli_case(no-gnuplot RC 0 ARGS "${_bundled}/ruan-et-al.csv|--plot|fit.svg"
                    GNUPLOT /nonexistent/gnuplot REGEX "gnuplot not found"
                    PRESENT "fit.svg.gp" ABSENT "fit.svg")
  # Bad inputs: exit 2, one line naming file:line:column and the reason, no output at all.
  foreach(case
      "missing-file|does-not-exist.csv: error: cannot open file"
      "empty|empty.csv:1:1: error: empty file"
      "header-only|header-only.csv:2:1: error: header only"
      "missing-column|missing-column.csv:1:[0-9]+: error: missing required column 'psi_a' or 'phi_a'"
      "unknown-unit|unknown-unit.csv:1:9: error: column 'sigma3_psi': unknown unit suffix"
      "duplicate-column|duplicate-column.csv:1:26: error: duplicate column 'G_MPa'"
      "non-numeric|non-numeric.csv:3:11: error: column 'G_MPa': not a number"
      "nan|nan.csv:2:11: error: column 'G_MPa': not a finite number"
      "inf|inf.csv:2:7: error: column 'sigma3_kPa': not a finite number"
      "negative-e|negative-e.csv:2:1: error: column 'e': value -0.6 out of range"
      "psi-one|psi-one.csv:2:5: error: column 'psi_a': value 1.0 out of range"
      "phi-range|phi-range.csv:2:5: error: column 'phi_a': value 1.2 out of range"
      "too-few-rows|too-few-rows.csv: error: the matrix fit has fewer rows \\(2\\) than free parameters \\(3\\)"
      "no-phi-tilde|no-phi-tilde.csv: error: phi_tilde .* is needed")
    string(FIND "${case}" "|" bar)
    string(SUBSTRING "${case}" 0 ${bar} name)
    math(EXPR bar "${bar} + 1")
    string(SUBSTRING "${case}" ${bar} -1 regex)
    if(name STREQUAL "missing-file")
      set(file "${_data}/does-not-exist.csv")
    else()
      set(file "${_data}/${name}.csv")
    endif()
    gapstiff_cli_case(bad-${name} RC 2 ARGS "${file}|${_outs}" REGEX "${regex}" ONE_LINE
                      ABSENT "${_all_outs}")
  endforeach()
  gapstiff_cli_case(bad-no-convergence RC 1
                    ARGS "${_bundled}/dem-natural.csv|--stage|joint|--fit-phi-tilde|--loss|cauchy|--max-iterations|1|${_outs}"
                    REGEX "did not converge \\(NO_CONVERGENCE" ONE_LINE ABSENT "${_all_outs}")
  # Ceres's own refusals (glog) never reach stderr: a rank-deficient Jacobian is said in the
  # report, once.
  gapstiff_cli_case(rank-deficient-quiet RC 0 QUIET
                    ARGS "${_data}/constant-G.csv|--stage|joint|--fit-phi-tilde"
                    STDOUT "NO INTERVALS: the covariance of the joint")
  gapstiff_cli_case(bad-fix RC 2 ARGS "${_bundled}/dem-natural.csv|--fix|beta=1|${_outs}"
                    REGEX "unknown parameter 'beta'" ONE_LINE ABSENT "${_all_outs}")
  gapstiff_cli_case(bad-fix-value RC 2 ARGS "${_bundled}/dem-natural.csv|--fix|n=1.5|${_outs}"
                    REGEX "out of the physical range" ONE_LINE ABSENT "${_all_outs}")
  gapstiff_cli_case(bad-preset RC 2 ARGS "${_bundled}/dem-natural.csv|--preset|nope|${_outs}"
                    REGEX "unknown preset" ONE_LINE ABSENT "${_all_outs}")
  gapstiff_cli_case(bad-plot-format RC 2 ARGS "${_bundled}/dem-natural.csv|--plot|fit.pdf|--json|out.json"
                    REGEX "unknown picture format" ONE_LINE ABSENT "fit.pdf|fit.pdf.gp|out.json")
  gapstiff_cli_case(bad-option RC 2 ARGS "${_bundled}/dem-natural.csv|--stage|sideways|--json|out.json"
                    ABSENT "out.json")
  # An output that cannot be written: exit 1 and none of the other outputs either.
  # An output whose folder does not exist is refused before any work, by its option (exit 2).
  gapstiff_cli_case(unwritable-output RC 2
                    ARGS "${_bundled}/dem-natural.csv|--json|out.json|--plot|fit.svg|--residuals|/nonexistent/dir/res.csv"
                    REGEX "--residuals: error: '/nonexistent/dir/res.csv': the folder '/nonexistent/dir' does not exist"
                    ABSENT "out.json|fit.svg|fit.svg.gp")
endif()
