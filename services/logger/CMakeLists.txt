# Logger domain library (no DDS): the Recorder (samples as received -> MCAP files with omgidl
# schemas, flush, rotation, disk errors), the IDL schema texts, and the configuration.
ece_library(ece_logger
  SOURCES recorder.cpp attempts.cpp idl_schema.cpp logger_config.cpp
  HEADERS recorder.hpp attempts.hpp idl_schema.hpp logger_config.hpp
  PUBLIC_LIBS ece_core ece_mcap ece_idl yaml-cpp)

# The Foxglove views of recorded samples (views.hpp): decodes a few topics with our message
# types and draws them with common/foxglove.
ece_library(ece_logger_views
  SOURCES views.cpp
  HEADERS views.hpp
  PUBLIC_LIBS ece_logger ece_foxglove_views ece_convert_planning ece_robot ece_bus_api)

ece_gtest(logger_test
  SOURCES test/logger_test.cpp test/views_test.cpp test/attempts_test.cpp
  LIBS ece_logger_views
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
  ece_service(logger SOURCES main.cpp LIBS ece_logger_views ece_foxglove_ws)
  ece_service_config(logger)
  # A real logger of one vendor, a publisher of the other. Domains: ece_service_test gives
  # each client vendor 10 ids from DOMAIN_BASE; we use four each (fastdds client 46-49,
  # cyclonedds client 56-59; 50-52 are ece_log_test's, 53-54 logger_bench's).
  ece_service_test(SERVICE logger SOURCES test/logger_service_test.cpp
    LIBS ece_logger DOMAIN_BASE 46 TIMEOUT 120)
endif()

# logger_bench (bench/logger_bench.cpp): writers at rate and a real logger process; every
# sample's sequence number read back from the file, write throughput against dd's, the
# logger's peak memory. logger_bench publishes with Fast DDS, logger_bench_cyclonedds with
# Cyclone DDS (`logger_bench --vendor cyclonedds` runs it); --logger-vendor picks the logger.
# The smoke test (domain 54; 53 is the bench's default) fails when a sample is lost.
if(TARGET ece_service_runner AND ECE_BUILD_TESTS)
  foreach(vendor IN LISTS ECE_VENDORS)
    if(vendor STREQUAL "fastdds")
      set(bench logger_bench)
    else()
      set(bench logger_bench_${vendor})
    endif()
    add_executable(${bench} bench/logger_bench.cpp)
    target_link_libraries(${bench} PRIVATE ece_mcap ece_bus_${vendor} ece_test_support CLI11::CLI11
      nlohmann_json::nlohmann_json)
    target_compile_definitions(${bench} PRIVATE ECE_BENCH_VENDOR="${vendor}")
    ece_warnings(${bench})
    set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
    add_dependencies(${bench} ece_logger_fastdds ece_logger_cyclonedds)
  endforeach()
  add_dependencies(logger_bench logger_bench_cyclonedds)
  ece_bench_smoke(bench_smoke_logger_bench TARGET logger_bench EXPECT lost
    ARGS --publishers 2 --rate 100 --seconds 2 --cloud-hz 5 --domain 54 --dd-mb 16 --timeout 100
         --out ${CMAKE_CURRENT_BINARY_DIR}/logger_bench_smoke.mcap)
endif()
