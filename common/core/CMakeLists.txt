# ece_core: the error type, YAML helpers, file reading, rpy, install paths and the object
# catalog. Everything else builds on it; it depends on nothing of ours.
ece_library(ece_core
  SOURCES yaml.cpp file.cpp paths.cpp object_catalog.cpp
  PUBLIC_LIBS Eigen3::Eigen yaml-cpp)

ece_gtest(ece_core_test
  SOURCES test/core_test.cpp
  LIBS ece_core
  LABELS unit TIMEOUT 60)
