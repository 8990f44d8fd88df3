# ece_foxglove_ws: a Foxglove WebSocket server (foxglove.websocket.v1) that serves channels live to
# the Foxglove app. WebSocket and TCP from Boost.Beast / Asio (Debian's libboost-system-dev and
# the Boost 1.74 headers it brings, deploy/setup.sh); JSON from nlohmann-json3-dev. Neither shows
# in server.hpp. README.md: the subset of the protocol and the decisions.
find_package(Boost 1.74 REQUIRED COMPONENTS system)

ece_library(ece_foxglove_ws
  SOURCES server.cpp
  HEADERS server.hpp
  PUBLIC_LIBS ece_core
  PRIVATE_LIBS Boost::system nlohmann_json::nlohmann_json Threads::Threads)

ece_gtest(foxglove_ws_test
  SOURCES test/foxglove_ws_test.cpp
  LIBS ece_foxglove_ws Boost::system nlohmann_json::nlohmann_json
  LABELS unit TIMEOUT 120)

# The third-party check: Foxglove's own client, FoxgloveClient of the npm package
# @foxglove/ws-protocol (over the npm package ws, tests/node), connects to foxglove_ws_serve_test,
# checks serverInfo and advertise, subscribes, receives messages with exact payloads and
# timestamps, and unsubscribes (tests/node/foxglove_ws_check.mjs). The second test proves the
# check catches a wrong timestamp. Needs node and `npm ci --prefix tests/node`; fails (never
# skips) without them.
if(ECE_BUILD_TESTS)
  add_executable(foxglove_ws_serve_test test/serve_test.cpp)
  target_link_libraries(foxglove_ws_serve_test PRIVATE ece_foxglove_ws)
  ece_warnings(foxglove_ws_serve_test)
  foreach(mode IN ITEMS match wrong_timestamp)
    if(mode STREQUAL match)
      set(test foxglove_ws_client)
    else()
      set(test foxglove_ws_client_detects_a_wrong_timestamp)
    endif()
    add_test(NAME ${test}
      COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:foxglove_ws_serve_test>
              -DNODE_DIR=${CMAKE_SOURCE_DIR}/tests/node -DMODE=${mode}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/test/client_check.cmake)
    set_tests_properties(${test} PROPERTIES LABELS interop TIMEOUT 60)
  endforeach()
endif()
