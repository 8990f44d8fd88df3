# `ece` is the Fast DDS build; `ece_cyclonedds` the same tool on Cyclone DDS.
foreach(vendor IN LISTS ECE_VENDORS)
  add_executable(ece_cli_${vendor} ece.cpp)
  # ece_convert, ece_render (lookAt) and ece_vis: `ece picture`.
  target_link_libraries(ece_cli_${vendor} PRIVATE ece_bus_${vendor} ece_idl ece_convert ece_render ece_vis CLI11::CLI11)
  ece_warnings(ece_cli_${vendor})
endforeach()
set_target_properties(ece_cli_fastdds PROPERTIES OUTPUT_NAME ece)
set_target_properties(ece_cli_cyclonedds PROPERTIES OUTPUT_NAME ece_cyclonedds)

# The embedded demo's driver (plays the simulated camera, calls perception + grasp planner).
if(TARGET ece_render)
  add_executable(ece_demo ece_demo.cpp)
  target_link_libraries(ece_demo PRIVATE ece_bus_fastdds ece_render ece_convert CLI11::CLI11)
  ece_warnings(ece_demo)
endif()

install(TARGETS ece_cli_fastdds ece_cli_cyclonedds RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET ece_demo)
  install(TARGETS ece_demo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# `ece order` / `ece status` exit codes against the other vendor's task manager (domain 224).
if(ECE_BUILD_TESTS AND TARGET ece_task_manager_cyclonedds)
  add_test(NAME ece_cli_order_status
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/ece_order_status_test.sh $<TARGET_FILE:ece_cli_fastdds>
      $<TARGET_FILE:ece_cli_cyclonedds> $<TARGET_FILE:ece_task_manager_cyclonedds> 224)
  set_tests_properties(ece_cli_order_status PROPERTIES LABELS integration TIMEOUT 120)
endif()

# `ece picture` exit codes, and a picture from a cloud, graph and plan the other vendor's
# `ece topic pub` publishes (domain 133).
if(ECE_BUILD_TESTS)
  add_test(NAME ece_cli_picture
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/ece_picture_test.sh $<TARGET_FILE:ece_cli_fastdds>
      $<TARGET_FILE:ece_cli_cyclonedds> 133)
  set_tests_properties(ece_cli_picture PROPERTIES LABELS integration TIMEOUT 120)
endif()

# `ece-log`: inspect, export, repair, label and replay MCAP logs (replay publishes with Fast DDS).
find_package(Protobuf REQUIRED)
add_executable(ece_log ece_log.cpp)
target_link_libraries(ece_log PRIVATE ece_bus_fastdds ece_idl ece_mcap protobuf::libprotobuf CLI11::CLI11 nlohmann_json::nlohmann_json)
ece_warnings(ece_log)
set_target_properties(ece_log PROPERTIES OUTPUT_NAME ece-log)
install(TARGETS ece_log RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(ECE_BUILD_TESTS)
  ece_gtest(ece_log_test SOURCES test/ece_log_test.cpp LIBS ece_mcap ece_idl ece_foxglove_proto ece_test_support LABELS integration TIMEOUT 120)
  # Replay across vendors: domain 52 (bus_bench picks random ids in 180-219); the round trip
  # through two real loggers: domains 50 and 51.
  target_compile_definitions(ece_log_test PRIVATE ECE_LOG_BIN="$<TARGET_FILE:ece_log>"
                             ECE_CLI_CYCLONEDDS="$<TARGET_FILE:ece_cli_cyclonedds>"
                             ECE_LOGGER_BIN="$<TARGET_FILE:ece_logger_cyclonedds>")
  add_dependencies(ece_log_test ece_log ece_cli_cyclonedds ece_logger_cyclonedds)
endif()
