# ece_pointcloud: vendor-neutral XYZ cloud + sensor_msgs/PointCloud2 layout decode/encode.
ece_library(ece_pointcloud
  SOURCES point_cloud.cpp
  PUBLIC_LIBS ece_core Eigen3::Eigen)

ece_gtest(ece_pointcloud_test
  SOURCES test/point_cloud_test.cpp
  LIBS ece_pointcloud
  LABELS unit)
