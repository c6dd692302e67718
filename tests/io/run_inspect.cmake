# Runs PROGRAM with ARGS (a ;-list), checks the exit code (EXPECT_RC) and that stdout+stderr match
# the regular expression EXPECT (newlines folded into spaces). Used by the puppetry-inspect tests.
file(MAKE_DIRECTORY ${WORKDIR})
execute_process(COMMAND ${PROGRAM} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                WORKING_DIRECTORY ${WORKDIR} TIMEOUT 100)
set(all "${out}${err}")
string(REPLACE "\n" " " flat "${all}")
message("${all}")
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}")
endif()
if(NOT flat MATCHES "${EXPECT}")
  message(FATAL_ERROR "output does not match '${EXPECT}'")
endif()
