# Multi-process tests of the closed loop (label e2e). The simulator and the executor are
# built on different vendors: the robot interface must hold across them. Domains 230-232, 143.
ece_gtest(robot_loop_test SOURCES robot_loop_test.cpp
  LIBS ece_convert ece_hybrid_automaton ece_bus_fastdds ece_test_support LABELS e2e TIMEOUT 120)
target_compile_definitions(robot_loop_test PRIVATE
  ECE_SIMULATOR_BIN="$<TARGET_FILE:ece_simulator_fastdds>"
  ECE_EXECUTOR_BIN="$<TARGET_FILE:ece_contingency_executor_cyclonedds>")
add_dependencies(robot_loop_test ece_simulator_fastdds ece_contingency_executor_cyclonedds)

# Whole orders through the five processes (domains 140-142); each test is one order.
set(ECE_ORDER_TEST_BINS ece_simulator_fastdds ece_perception_fastdds ece_perception_cyclonedds
  ece_grasp_planner_fastdds ece_grasp_planner_cyclonedds ece_contingency_executor_fastdds ece_task_manager_fastdds
  ece_logger_cyclonedds)
ece_gtest(order_test SOURCES order_test.cpp LIBS ece_bus_fastdds ece_mcap ece_foxglove_proto ece_test_support
  LABELS e2e TIMEOUT 1500)
target_compile_definitions(order_test PRIVATE ECE_BIN_DIR="$<TARGET_FILE_DIR:ece_simulator_fastdds>")
add_dependencies(order_test ${ECE_ORDER_TEST_BINS})
# Five processes with a 100 Hz control loop each: alone on the CI machine's two cores, so that
# another suite's load does not turn into control overruns.
set_tests_properties(order_test PROPERTIES RUN_SERIAL TRUE)
