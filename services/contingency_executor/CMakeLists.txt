# Contingency executor domain library (no DDS): runs approach policies and hybrid automata
# on a RobotInterface, switches evaluated by common/hybrid_automaton's HaModeMonitor.
ece_library(ece_contingency_executor
  SOURCES mode_program.cpp executor.cpp
  HEADERS robot_interface.hpp mode_program.hpp executor.hpp
  PUBLIC_LIBS ece_core ece_hybrid_automaton ece_robot Eigen3::Eigen)

ece_gtest(contingency_executor_test
  SOURCES test/executor_test.cpp
  LIBS ece_contingency_executor yaml-cpp
  LABELS unit TIMEOUT 120)
