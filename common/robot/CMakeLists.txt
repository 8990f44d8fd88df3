find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)  # COLLADA, OBJ and PLY collision meshes (STL is parsed by mesh.cpp)
# The URDF is pre-scanned (element counts, every number finite) before urdfdom loads it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

ece_library(ece_robot
  SOURCES robot_model.cpp mesh.cpp collision.cpp robot_setup.cpp inverse_kinematics.cpp explain.cpp
  PUBLIC_LIBS ece_core Eigen3::Eigen
  PRIVATE_LIBS ${urdfdom_LIBRARIES} fcl assimp::assimp PkgConfig::TINYXML2)
target_include_directories(ece_robot SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})

ece_gtest(ece_robot_test
  SOURCES test/robot_model_test.cpp test/collision_test.cpp test/mesh_test.cpp test/robot_setup_test.cpp test/inverse_kinematics_test.cpp
  LIBS ece_robot
  LABELS unit TIMEOUT 60)

if(ECE_BUILD_TESTS)
  # check() cost of the Panda with spheres vs meshes (BENCHMARKS.md).
  add_executable(collision_bench bench/collision_bench.cpp)
  target_link_libraries(collision_bench PRIVATE ece_robot CLI11::CLI11 nlohmann_json::nlohmann_json)
  ece_warnings(collision_bench)
  ece_bench_smoke(bench_smoke_collision_bench TARGET collision_bench EXPECT meshes_over_spheres
    ARGS --panda ${ECE_SHARED_DIR}/data/robots/panda --count 200)
endif()
