# Wire messages <-> domain types, validated at the boundary. No DDS: only the generated
# message classes (ece_msgs) and the domain libraries.
ece_library(ece_convert
  SOURCES convert.cpp point_cloud.cpp
  PUBLIC_LIBS ece_msgs ece_ece_graph ece_hybrid_automaton ece_pointcloud Eigen3::Eigen)

ece_gtest(convert_test
  SOURCES test/convert_test.cpp test/point_cloud_msg_test.cpp
  LIBS ece_convert
  LABELS unit)

# The grasp request/plan conversions need the grasp planner's domain types, which live in
# services/grasp_planner (configured after common/). Target names resolve at generate time,
# so the forward reference works whenever that folder is part of the build.
if(ECE_ONLY STREQUAL "" OR "services/grasp_planner" IN_LIST ECE_ONLY)
  ece_library(ece_convert_grasp
    SOURCES grasp.cpp
    PUBLIC_LIBS ece_convert ece_grasp_planner)
  ece_gtest(convert_grasp_test
    SOURCES test/convert_grasp_test.cpp
    LIBS ece_convert_grasp
    LABELS unit)
endif()

# The plan request/result, policy and belief conversions need the motion planner's domain
# types (services/motion_planner, configured after common/), resolved at generate time
# like ece_convert_grasp's.
if(ECE_ONLY STREQUAL "" OR "services/motion_planner" IN_LIST ECE_ONLY)
  ece_library(ece_convert_planning
    SOURCES planning.cpp
    PUBLIC_LIBS ece_convert ece_motion_planner)
  ece_gtest(convert_planning_test
    SOURCES test/convert_planning_test.cpp
    LIBS ece_convert_planning
    LABELS unit
    TIMEOUT 120)
  if(TARGET convert_planning_test)
    target_compile_definitions(convert_planning_test PRIVATE ECE_SCENES_DIR="${CMAKE_SOURCE_DIR}/deploy/scenes")
  endif()
endif()
