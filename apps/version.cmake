# Writes version.cpp with `git describe` of the source tree; rewritten only
# when the description changes, so rebuilds stay incremental.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE REEFSPH_GIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR REEFSPH_GIT STREQUAL "")
  set(REEFSPH_GIT "unknown")
endif()
set(content "namespace reefsph { const char* code_version() { return \"${VERSION}+${REEFSPH_GIT}\"; } }\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT "${old}" STREQUAL "${content}")
  file(WRITE ${OUT} "${content}")
endif()
