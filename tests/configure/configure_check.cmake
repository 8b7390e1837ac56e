# cmake -DSOURCE=<dir> -DBINARY=<dir> -DGENERATOR=<name> [-DOPTIONS=<-Dx=y|-Dz=w>]
#       [-DEXPECT_FAILURE=ON] [-DEXPECT_OUTPUT=<regex>] [-DREJECT_OUTPUT=<regex>] -P configure_check.cmake
#
# Configures SOURCE into a fresh BINARY (configure only, no build) with OPTIONS ('|'-separated)
# and fails unless the configure succeeds (or, with EXPECT_FAILURE, fails), its output matches
# EXPECT_OUTPUT and does not match REJECT_OUTPUT (white space in the output counts as one space).
file(REMOVE_RECURSE ${BINARY})
string(REPLACE "|" ";" options "${OPTIONS}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G ${GENERATOR} ${options}
  RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
# CMake wraps the lines of error messages: match against the output with all runs of white
# space made one space.
string(REGEX REPLACE "[ \t\r\n]+" " " output "${output}${errors}")
if(EXPECT_FAILURE AND result EQUAL 0)
  message(FATAL_ERROR "The configure with ${OPTIONS} succeeded; it should have failed:\n${output}")
elseif(NOT EXPECT_FAILURE AND NOT result EQUAL 0)
  message(FATAL_ERROR "The configure with ${OPTIONS} failed:\n${output}")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT output MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "The configure's output does not match '${EXPECT_OUTPUT}':\n${output}")
endif()
if(DEFINED REJECT_OUTPUT AND output MATCHES "${REJECT_OUTPUT}")
  message(FATAL_ERROR "The configure's output matches '${REJECT_OUTPUT}':\n${output}")
endif()
file(REMOVE_RECURSE ${BINARY})
