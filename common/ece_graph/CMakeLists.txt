ece_library(ece_ece_graph
  SOURCES ece_graph.cpp
  PUBLIC_LIBS ece_core Eigen3::Eigen)

ece_gtest(ece_graph_test
  SOURCES test/ece_graph_test.cpp
  LIBS ece_ece_graph
  LABELS unit)
