# ctest helper: runs COMMAND (a ;-list) and fails unless its standard output equals the file EXPECTED.
# Used to keep the generated documents (docs/spec.md, docs/spec.schema.json) current.
execute_process(COMMAND ${COMMAND} OUTPUT_VARIABLE actual RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${COMMAND} exited with ${status}")
endif()
file(READ ${EXPECTED} expected)
if(NOT actual STREQUAL expected)
  message(FATAL_ERROR "${EXPECTED} is stale: run scripts/generate_docs.sh and commit the result")
endif()
