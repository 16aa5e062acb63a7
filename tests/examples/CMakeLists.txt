# The example programs as a user runs them: the main job on bundled data, and bad input.
set(evaluate $<TARGET_FILE:gapstiff_evaluate>)
set(data "${PROJECT_SOURCE_DIR}/examples/data")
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
gapstiff_expect_refusal(evaluate:refuses-missing-file "no-such-file.csv: cannot open"
  ${evaluate} --states no-such-file.csv)
gapstiff_expect_refusal(evaluate:refuses-bad-cell "bad-cell.csv:3:2: not a number in column 'psi_a': 'x'"
  ${evaluate} --states "${CMAKE_CURRENT_SOURCE_DIR}/data/bad-cell.csv")
gapstiff_expect_refusal(evaluate:refuses-missing-column "missing required column 'psi_a'"
  ${evaluate} --states "${CMAKE_CURRENT_SOURCE_DIR}/data/missing-column.csv")
gapstiff_expect_refusal(evaluate:refuses-incomplete-state "one state needs --e, --psi-a and --sigma3-kPa"
  ${evaluate} --e 0.5)
