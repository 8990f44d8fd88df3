# Helpers of the process tests (start a service by PID, wait for its health): header-only.
add_library(ece_test_support INTERFACE)
ece_include_interface(ece_test_support INTERFACE)
target_link_libraries(ece_test_support INTERFACE ece_core)
