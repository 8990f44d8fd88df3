add_test(NAME ece_cli_pub_echo_list_hz
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ece_cli_test.sh $<TARGET_FILE:ece_cli_fastdds> $<TARGET_FILE:ece_cli_cyclonedds> 45)
set_tests_properties(ece_cli_pub_echo_list_hz PROPERTIES LABELS integration TIMEOUT 90)

# Across services, in-process: the grasp planner's approach and slide requests
# (motion_feasibility) planned by the motion planner library.
ece_gtest(grasp_motion_test SOURCES grasp_motion_test.cpp
  LIBS ece_grasp_motion ece_grasp_test_graphs ece_motion_planner LABELS unit TIMEOUT 120)
