# CTest foxglove_ws_client (MODE=match) and foxglove_ws_client_detects_a_wrong_timestamp
# (MODE=wrong_timestamp): foxglove_ws_serve_test serves on 127.0.0.1 (ephemeral port) and its
# stdout, the "port N" line, is piped into node on tests/node/foxglove_ws_check.mjs, where
# Foxglove's FoxgloveClient (@foxglove/ws-protocol) checks what the server says and sends.
# wrong_timestamp makes the server send message 3 one nanosecond late and requires the check to
# fail naming it.
#   cmake -DSERVER=... -DNODE_DIR=<src>/tests/node -DMODE=match -P client_check.cmake
foreach(var SERVER NODE_DIR MODE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "client_check.cmake: -D${var}=... is required")
  endif()
endforeach()

include(${NODE_DIR}/require_node.cmake)
ece_require_node(NODE_DIR ${NODE_DIR} PACKAGES @foxglove/ws-protocol ws)

set(messages 50)
if(MODE STREQUAL "match")
  set(server_args --messages ${messages})
elseif(MODE STREQUAL "wrong_timestamp")
  set(server_args --messages ${messages} --wrong-timestamp)
else()
  message(FATAL_ERROR "client_check.cmake: MODE must be match or wrong_timestamp, not '${MODE}'")
endif()

# Both run at once; the pipe carries the port. The server exits when the client has gone.
execute_process(
  COMMAND ${SERVER} ${server_args}
  COMMAND ${NODE} ${NODE_DIR}/foxglove_ws_check.mjs ${messages}
  RESULTS_VARIABLE codes OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 50)
list(LENGTH codes n)
if(n LESS 2)
  message(FATAL_ERROR "FAIL: the server or node did not run (${codes})\n${out}${err}")
endif()
list(GET codes 0 server_rc)
list(GET codes 1 node_rc)
message(STATUS "output:\n${out}${err}")

if(NOT server_rc EQUAL 0)
  message(FATAL_ERROR "FAIL: foxglove_ws_serve_test exited with ${server_rc} (see above)")
endif()
if(MODE STREQUAL "match")
  if(NOT node_rc EQUAL 0)
    message(FATAL_ERROR "FAIL: Foxglove's client does not see what foxglove_ws serves (node exit ${node_rc}, see above)")
  endif()
else()
  if(node_rc EQUAL 0)
    message(FATAL_ERROR "FAIL: the check passed a server that sent message 3 with a wrong timestamp")
  endif()
  if(NOT "${out}${err}" MATCHES "message 3: timestamp 1700000000126456799, expected 1700000000126456798")
    message(FATAL_ERROR "FAIL: the check failed (node exit ${node_rc}) but did not name message 3's timestamp")
  endif()
endif()
