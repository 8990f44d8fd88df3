# ece_planning: the motion-planning API that is not the planners -- PlanRequest, PlanResult,
# PlannerParams with their one description (paramFields), the validated PlanningProblem,
# and scene loading. No OMPL, no planner code: clients (grasp planner, executor, simulator)
# build requests with it; services/motion_planner implements the planners on top of it.
ece_library(ece_planning
  SOURCES params.cpp request.cpp scene.cpp
  PUBLIC_LIBS ece_core ece_policy ece_robot Eigen3::Eigen)

ece_gtest(ece_planning_test
  SOURCES test/planning_test.cpp test/scene_test.cpp
  LIBS ece_planning
  LABELS unit TIMEOUT 60)
if(TARGET ece_planning_test)
  target_compile_definitions(ece_planning_test PRIVATE ECE_README="${CMAKE_SOURCE_DIR}/services/motion_planner/README.md")
endif()
