# Multi-process tests of the closed loop (label e2e). The simulator and the executor are
# built on different vendors: the robot interface must hold across them. Domains 230-232.
ece_gtest(robot_loop_test SOURCES robot_loop_test.cpp
  LIBS ece_convert ece_hybrid_automaton ece_bus_fastdds ece_test_support LABELS e2e TIMEOUT 120)
target_compile_definitions(robot_loop_test PRIVATE
  ECE_SIMULATOR_BIN="$<TARGET_FILE:ece_simulator_fastdds>"
  ECE_EXECUTOR_BIN="$<TARGET_FILE:ece_contingency_executor_cyclonedds>")
add_dependencies(robot_loop_test ece_simulator_fastdds ece_contingency_executor_cyclonedds)
