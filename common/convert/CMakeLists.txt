# Wire messages <-> the domain types that common/ defines, validated at the boundary. No
# DDS: only the generated message classes (ece_msgs) and the domain libraries. A service's
# own request/reply types have their wire adapter in the service's folder (wire.hpp).
ece_library(ece_convert
  SOURCES convert.cpp point_cloud.cpp
  HEADERS convert.hpp point_cloud.hpp
  PUBLIC_LIBS ece_core ece_msgs ece_ece_graph ece_hybrid_automaton ece_pointcloud Eigen3::Eigen)

ece_gtest(convert_test
  SOURCES test/convert_test.cpp test/point_cloud_msg_test.cpp
  LIBS ece_convert
  LABELS unit)

# Motion planning on the wire (PlanRequest, PlanResult, Policy, Belief, ContactState,
# Surface): shared by the motion planner and its clients; links no planner.
ece_library(ece_convert_planning
  SOURCES planning.cpp
  HEADERS planning.hpp
  PUBLIC_LIBS ece_convert ece_planning)
