# Logger domain library (no DDS): the Recorder (samples as received -> MCAP files with omgidl
# schemas, flush, rotation, disk errors), the IDL schema texts, and the configuration.
ece_library(ece_logger
  SOURCES recorder.cpp idl_schema.cpp logger_config.cpp
  HEADERS recorder.hpp idl_schema.hpp logger_config.hpp
  PUBLIC_LIBS ece_core ece_mcap ece_idl yaml-cpp)

ece_gtest(logger_test
  SOURCES test/logger_test.cpp
  LIBS ece_logger
  LABELS unit TIMEOUT 120)

# The third-party check: Foxglove's omgidl parser and CDR reader (npm, tests/node) decode a
# file with every IDL struct to the values our codec reads. Needs node and
# `npm ci --prefix tests/node`; fails (never skips) without them.
if(ECE_BUILD_TESTS)
  add_executable(logger_write_all_types test/write_all_types.cpp)
  target_link_libraries(logger_write_all_types PRIVATE ece_logger nlohmann_json::nlohmann_json)
  ece_warnings(logger_write_all_types)
  add_test(NAME logger_foxglove_reads_omgidl
    COMMAND ${CMAKE_COMMAND} -DWRITER=$<TARGET_FILE:logger_write_all_types> -DIDL_DIR=${CMAKE_SOURCE_DIR}/idl
            -DNODE_DIR=${CMAKE_SOURCE_DIR}/tests/node -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/foxglove_check
            -P ${CMAKE_CURRENT_SOURCE_DIR}/test/foxglove_check.cmake)
  set_tests_properties(logger_foxglove_reads_omgidl PROPERTIES LABELS interop TIMEOUT 60)
endif()

# The logger process: ece_logger_fastdds and ece_logger_cyclonedds.
if(TARGET ece_service_runner)
  ece_service(logger SOURCES main.cpp LIBS ece_logger)
  ece_service_config(logger)
  # A real logger of one vendor, a publisher of the other. Domains: ece_service_test gives
  # each client vendor 10 ids from DOMAIN_BASE; we use two each (fastdds client 46-47,
  # cyclonedds client 56-57; 46-59 are used by no other test).
  ece_service_test(SERVICE logger SOURCES test/logger_service_test.cpp
    LIBS ece_logger DOMAIN_BASE 46 TIMEOUT 120)
endif()
