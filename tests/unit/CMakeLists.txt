ece_gtest(wire_roundtrip_test SOURCES wire_roundtrip_test.cpp LIBS ece_bus_fastdds ece_idl LABELS unit)

# Vendor headers may appear only in the two bus backends.
add_test(NAME vendor_headers_confined
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_vendor_headers.cmake)
set_tests_properties(vendor_headers_confined PROPERTIES LABELS unit)
# common/ never includes services/, no service includes another (CONTRIBUTING.md). The
# self-test feeds it a tree with one wrong-way include and expects the failure.
add_test(NAME layering
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
add_test(NAME layering_detects_a_wrong_way_include
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering_fixture -DMIN_FILES=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)
set_tests_properties(layering_detects_a_wrong_way_include PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "common/geometry/wrong.cpp: common/ includes services/alpha/alpha.hpp.*services/alpha/alpha.cpp: service alpha includes services/beta/beta.hpp")
ece_gtest(config_test SOURCES config_test.cpp LIBS ece_service_runner LABELS unit)

# Request/reply semantics per vendor (one process; the cross-vendor pairs are in interop/).
set(domain 40)
foreach(vendor fastdds cyclonedds)
  ece_gtest(bus_request_reply_test_${vendor} SOURCES bus_request_reply_test.cpp LIBS ece_bus_${vendor} ece_test_support LABELS unit TIMEOUT 60)
  if(TARGET bus_request_reply_test_${vendor})
    target_compile_definitions(bus_request_reply_test_${vendor} PRIVATE ECE_TEST_DOMAIN=${domain})
  endif()
  math(EXPR domain "${domain} + 1")
endforeach()
ece_gtest(health_throttle_test SOURCES health_throttle_test.cpp LIBS ece_service_runner LABELS unit)

# Raw samples' source fields and in-place typed writes per vendor, one process (domains 43,
# 44; the cross-vendor pairs are interop_source_*).
set(domain 43)
foreach(vendor fastdds cyclonedds)
  ece_gtest(bus_source_test_${vendor} SOURCES bus_source_test.cpp LIBS ece_bus_${vendor} LABELS unit TIMEOUT 60)
  if(TARGET bus_source_test_${vendor})
    target_compile_definitions(bus_source_test_${vendor} PRIVATE ECE_TEST_DOMAIN=${domain})
  endif()
  math(EXPR domain "${domain} + 1")
endforeach()
