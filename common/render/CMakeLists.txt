# ece_render: scene description (YAML), pinhole depth camera by ray casting, sensor
# noise, and the scene's ground truth. Shared by perception tests/benchmarks and the simulator.
ece_library(ece_render
  SOURCES scene.cpp depth_camera.cpp ground_truth.cpp
  PUBLIC_LIBS ece_core ece_pointcloud Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)

ece_gtest(ece_render_test
  SOURCES test/render_test.cpp
  LIBS ece_render
  LABELS unit)
