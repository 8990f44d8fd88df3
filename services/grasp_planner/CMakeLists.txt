# Grasp planner domain library (no DDS). The lead's service main links ece_grasp_planner.
ece_library(ece_grasp_planner
  SOURCES
    grasp_model.cpp
    planner_config.cpp
    grasp_planner.cpp
    automaton_builder.cpp
    pddl_export.cpp
    bin_picking.cpp
  PUBLIC_LIBS ece_core ece_ece_graph ece_hybrid_automaton Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)
target_compile_definitions(ece_grasp_planner PUBLIC
  ECE_GRASP_PLANNER_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

# Motion feasibility (check_motion): approach/slide phases as motion_planner requests.
# Apart from ece_grasp_planner so that the symbolic planner does not pull in OMPL and FCL.
if(TARGET ece_motion_planner)
  ece_library(ece_grasp_motion
    SOURCES motion_feasibility.cpp
    PUBLIC_LIBS ece_grasp_planner ece_motion_planner)
endif()

if(ECE_BUILD_TESTS)
  if(TARGET ece_grasp_motion)
    ece_gtest(grasp_motion_test SOURCES test/motion_feasibility_test.cpp LIBS ece_grasp_motion LABELS unit TIMEOUT 120)
  endif()
  ece_gtest(grasp_planner_test
    SOURCES
      test/grasp_model_test.cpp
      test/grasp_search_test.cpp
      test/automaton_builder_test.cpp
      test/pddl_export_test.cpp
    LIBS ece_grasp_planner
    LABELS unit)
endif()

# The grasp_planner process: ece_grasp_planner_fastdds and ece_grasp_planner_cyclonedds.
ece_service(grasp_planner SOURCES main.cpp LIBS ece_grasp_motion ece_convert_grasp ece_convert_planning)

# Integration: each vendor's test client against the other vendor's service process.
ece_service_test(SERVICE grasp_planner SOURCES test/grasp_planner_service_test.cpp
  LIBS ece_convert_grasp DOMAIN_BASE 60 TIMEOUT 240)
# check_motion's test also starts a motion_planner process of the client's vendor.
foreach(client IN LISTS ECE_VENDORS)
  if(TARGET grasp_planner_service_test_${client}_client AND TARGET ece_motion_planner_${client})
    target_compile_definitions(grasp_planner_service_test_${client}_client PRIVATE
      ECE_MOTION_PLANNER_BIN="$<TARGET_FILE:ece_motion_planner_${client}>")
    add_dependencies(grasp_planner_service_test_${client}_client ece_motion_planner_${client})
  endif()
endforeach()

if(ECE_BUILD_TESTS)
  # In-process selection timing, and with --over-dds the request-to-reply time against a
  # real ece_grasp_planner_fastdds process (hence the bus).
  add_executable(grasp_bench bench/grasp_bench.cpp)
  target_link_libraries(grasp_bench PRIVATE ece_grasp_planner ece_convert_grasp ece_bus_fastdds)
  target_compile_definitions(grasp_bench PRIVATE
    ECE_GRASP_PLANNER_SERVICE="$<TARGET_FILE:ece_grasp_planner_fastdds>"
    ECE_MOTION_PLANNER_SERVICE="$<TARGET_FILE:ece_motion_planner_fastdds>")
  add_dependencies(grasp_bench ece_grasp_planner_fastdds ece_motion_planner_fastdds)
  ece_warnings(grasp_bench)
endif()
