add_test(NAME ece_cli_pub_echo_list_hz
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_cli_test.sh $<TARGET_FILE:ece_cli_fastdds> $<TARGET_FILE:ece_cli_cyclonedds> 45)
set_tests_properties(ece_cli_pub_echo_list_hz PROPERTIES LABELS integration TIMEOUT 90)

# `ece call` with each vendor's tool against the other vendor's motion planner process
# (domains 130, 131), and the time-out exit code with no server.
if(TARGET ece_motion_planner_fastdds AND TARGET ece_motion_planner_cyclonedds)
  add_test(NAME ece_cli_call_cyclonedds_tool_fastdds_planner
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_call_test.sh $<TARGET_FILE:ece_cli_cyclonedds>
      $<TARGET_FILE:ece_motion_planner_fastdds> 130)
  add_test(NAME ece_cli_call_fastdds_tool_cyclonedds_planner
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_call_test.sh $<TARGET_FILE:ece_cli_fastdds>
      $<TARGET_FILE:ece_motion_planner_cyclonedds> 131)
  set_tests_properties(ece_cli_call_cyclonedds_tool_fastdds_planner ece_cli_call_fastdds_tool_cyclonedds_planner
    PROPERTIES LABELS integration TIMEOUT 150)
endif()

# `pub` input (10 MB clouds from --file and stdin across vendors, zero defaults, --strict,
# bad JSON, bad flags) and ece_demo's flags (domain 132).
if(TARGET ece_demo)
  add_test(NAME ece_cli_pub_input
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_cli_input_test.sh $<TARGET_FILE:ece_cli_fastdds>
      $<TARGET_FILE:ece_cli_cyclonedds> $<TARGET_FILE:ece_demo> 132)
  set_tests_properties(ece_cli_pub_input PROPERTIES LABELS integration TIMEOUT 240)
endif()

# Across services, in-process: the grasp planner's approach and slide requests
# (motion_feasibility) planned by the motion planner library.
ece_gtest(grasp_motion_test SOURCES grasp_motion_test.cpp
  LIBS ece_grasp_motion ece_grasp_test_graphs ece_motion_planner LABELS unit TIMEOUT 120)
