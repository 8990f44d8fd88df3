ece_gtest(wire_roundtrip_test SOURCES wire_roundtrip_test.cpp LIBS ece_bus_fastdds ece_idl LABELS unit)

# Vendor headers may appear only in the two bus backends.
add_test(NAME vendor_headers_confined
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_vendor_headers.cmake)
set_tests_properties(vendor_headers_confined PROPERTIES LABELS unit)
ece_gtest(config_test SOURCES config_test.cpp LIBS ece_service_runner LABELS unit)
