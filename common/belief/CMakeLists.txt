ece_library(ece_belief
  SOURCES belief.cpp
  PUBLIC_LIBS ece_robot Eigen3::Eigen)

ece_gtest(ece_belief_test
  SOURCES test/belief_test.cpp
  LIBS ece_belief
  LABELS unit TIMEOUT 60)
