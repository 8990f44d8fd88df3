find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
# The URDF is pre-scanned (element counts, every number finite) before urdfdom loads it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

ece_library(ece_robot
  SOURCES robot_model.cpp collision.cpp robot_setup.cpp inverse_kinematics.cpp
  PUBLIC_LIBS ece_core Eigen3::Eigen
  PRIVATE_LIBS ${urdfdom_LIBRARIES} fcl PkgConfig::TINYXML2)
target_include_directories(ece_robot SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})

ece_gtest(ece_robot_test
  SOURCES test/robot_model_test.cpp test/collision_test.cpp test/robot_setup_test.cpp test/inverse_kinematics_test.cpp
  LIBS ece_robot
  LABELS unit TIMEOUT 60)
