# The software version with its commit and dirty flag, for every record and JSON output.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE LDVRIG_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE LDVRIG_GIT_STATUS
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT LDVRIG_GIT_COMMIT)
  set(LDVRIG_GIT_COMMIT "unknown")
endif()
if(LDVRIG_GIT_STATUS)
  set(LDVRIG_GIT_DIRTY "true")
else()
  set(LDVRIG_GIT_DIRTY "false")
endif()
configure_file(${CMAKE_SOURCE_DIR}/cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/ldvrig/version.hpp @ONLY)
