add_test(NAME ece_cli_pub_echo_list_hz
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_cli_test.sh $<TARGET_FILE:ece_cli_fastdds> $<TARGET_FILE:ece_cli_cyclonedds> 45)
set_tests_properties(ece_cli_pub_echo_list_hz PROPERTIES LABELS integration TIMEOUT 90)
