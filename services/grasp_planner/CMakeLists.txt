# Grasp planner domain library (no DDS). The lead's service main links ece_grasp_planner.
ece_library(ece_grasp_planner
  SOURCES
    grasp_model.cpp
    planner_config.cpp
    grasp_planner.cpp
    automaton_builder.cpp
    pddl_export.cpp
    bin_picking.cpp
  PUBLIC_LIBS ece_ece_graph ece_hybrid_automaton Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)
target_compile_definitions(ece_grasp_planner PUBLIC
  ECE_GRASP_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

if(ECE_BUILD_TESTS)
  ece_gtest(grasp_planner_test
    SOURCES
      test/grasp_model_test.cpp
      test/grasp_search_test.cpp
      test/automaton_builder_test.cpp
      test/pddl_export_test.cpp
    LIBS ece_grasp_planner
    LABELS unit)

  add_executable(grasp_bench bench/grasp_bench.cpp)
  target_link_libraries(grasp_bench PRIVATE ece_grasp_planner)
  ece_warnings(grasp_bench)
endif()
