# ece_mcap: MCAP log files (writer, reader, recovery of truncated files). Debian packages no
# MCAP library; the format is small and specified (foxglove/mcap website/docs/spec).
# CRCs come from zlib, chunk compression from libzstd and liblz4 (deploy/setup.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MCAP_CODECS REQUIRED IMPORTED_TARGET zlib libzstd liblz4)

ece_library(ece_mcap
  SOURCES wire.cpp codec.cpp writer.cpp reader.cpp recover.cpp
  HEADERS mcap.hpp
  PUBLIC_LIBS ece_core
  PRIVATE_LIBS PkgConfig::MCAP_CODECS)

ece_gtest(mcap_test
  SOURCES test/mcap_test.cpp
  LIBS ece_mcap
  LABELS unit TIMEOUT 120)

# The third-party check: @mcap/core (npm, tests/node) reads what we write, rejects a damaged
# chunk, and writes a file that we read. Needs node and `npm ci --prefix tests/node`; fails
# (never skips) without them.
if(ECE_BUILD_TESTS)
  add_executable(mcap_interop test/mcap_interop.cpp)
  target_link_libraries(mcap_interop PRIVATE ece_mcap nlohmann_json::nlohmann_json)
  ece_warnings(mcap_interop)
  add_test(NAME mcap_third_party_reader
    COMMAND mcap_interop --node-dir ${CMAKE_SOURCE_DIR}/tests/node --work-dir ${CMAKE_CURRENT_BINARY_DIR}/interop)
  set_tests_properties(mcap_third_party_reader PROPERTIES LABELS interop TIMEOUT 60)
endif()
