# Runs COMMAND (a ;-list) and checks it fails with exit status EXPECT_RC and prints a line
# matching EXPECT_MESSAGE (on stdout or stderr). Used for error paths that need no hardware.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
message(STATUS "exit ${rc}\nstdout: ${out}\nstderr: ${err}")
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "expected exit status ${EXPECT_RC}, got ${rc}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_MESSAGE}")
  message(FATAL_ERROR "output does not match '${EXPECT_MESSAGE}'")
endif()
