# CTest logger_foxglove_reads_omgidl: logger_write_all_types writes a Recorder file with
# random samples of every IDL struct, then node on tests/node/logger_omgidl_check.mjs decodes
# it the way Foxglove does (@foxglove/omgidl-parser, @foxglove/omgidl-serialization) and
# compares every value with what our codec read.
#   cmake -DWRITER=... -DIDL_DIR=<src>/idl -DNODE_DIR=<src>/tests/node -DWORK_DIR=... -P foxglove_check.cmake
foreach(var WRITER IDL_DIR NODE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "foxglove_check.cmake: -D${var}=... is required")
  endif()
endforeach()

include(${NODE_DIR}/require_node.cmake)
ece_require_node(NODE_DIR ${NODE_DIR} PACKAGES @foxglove/omgidl-parser @foxglove/omgidl-serialization)

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${WRITER} ${IDL_DIR} ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE file
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: ${WRITER} exited with ${rc}")
endif()
execute_process(COMMAND ${NODE} ${NODE_DIR}/logger_omgidl_check.mjs ${file} ${WORK_DIR}/expected.json
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "FAIL: Foxglove's omgidl reader does not read ${file} as we do (node exit ${rc}, see above)")
endif()
