# A gapstiff-dem-series run stopped by a signal DELAY seconds in, then the same command again:
# the second run must complete (exit 0, the output written) instead of waiting on the first
# run's matrix lock. With SIGNAL=INT no lock may be left by the first run (the signal releases
# it); with SIGNAL=KILL the lock stays and the second run breaks it, its owner being gone.
# Variables (-D): EXE, ARGS ('|'-separated), OUT (the output file, in WORKDIR), WORKDIR, SIGNAL,
# DELAY, TIMEOUT.
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${WORKDIR}")
file(MAKE_DIRECTORY "${WORKDIR}")
execute_process(COMMAND timeout -s ${SIGNAL} ${DELAY} "${EXE}" ${args} WORKING_DIRECTORY "${WORKDIR}"
                RESULT_VARIABLE rc1 OUTPUT_VARIABLE out1 ERROR_VARIABLE err1)
file(GLOB_RECURSE first_locks "${WORKDIR}/*.lock")
set(locks ${first_locks})
file(GLOB_RECURSE temporaries "${WORKDIR}/*.tmp-*")
if(SIGNAL STREQUAL "INT" AND (locks OR temporaries))
  message(FATAL_ERROR "left after SIGINT: ${locks} ${temporaries}\nstderr:\n${err1}")
endif()
if(EXISTS "${WORKDIR}/${OUT}")
  message(FATAL_ERROR "the first run finished within ${DELAY} s: make it longer\n${err1}")
endif()
execute_process(COMMAND "${EXE}" ${args} WORKING_DIRECTORY "${WORKDIR}" TIMEOUT ${TIMEOUT}
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 0 OR NOT EXISTS "${WORKDIR}/${OUT}")
  message(FATAL_ERROR "the second run: exit ${rc2}\nstderr:\n${err2}\nfirst run (exit ${rc1}):\n${err1}")
endif()
file(GLOB_RECURSE locks "${WORKDIR}/*.lock")
if(locks)
  message(FATAL_ERROR "lock left after a complete run: ${locks}")
endif()
message(STATUS "ok: first run exit ${rc1} (left: ${first_locks}), second run exit 0\n${err2}")
