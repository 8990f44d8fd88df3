ece_library(ece_policy
  SOURCES policy.cpp observation.cpp
  PUBLIC_LIBS ece_belief ece_robot Eigen3::Eigen)

ece_gtest(ece_policy_test
  SOURCES test/policy_test.cpp
  LIBS ece_policy
  LABELS unit TIMEOUT 60)
