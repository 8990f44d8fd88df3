# ece_vis: pictures for people (the camera image with the ECE graph and the chosen grasp
# drawn on it). OpenCV stays in the .cpp: its types are not in the header, so users do not
# need its include path.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

ece_library(ece_vis
  SOURCES grasp_picture.cpp
  PUBLIC_LIBS ece_core ece_pointcloud ece_ece_graph ece_hybrid_automaton Eigen3::Eigen
  PRIVATE_LIBS opencv_core opencv_imgproc opencv_imgcodecs)
# OpenCV headers warn under -Wpedantic -Wshadow: include them as system headers.
target_include_directories(ece_vis SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Renders the demo bin (ece_render) and decodes the PNG with OpenCV.
ece_gtest(ece_vis_test
  SOURCES test/grasp_picture_test.cpp
  LIBS ece_vis ece_render opencv_core opencv_imgcodecs
  LABELS unit)
if(TARGET ece_vis_test)
  target_include_directories(ece_vis_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
