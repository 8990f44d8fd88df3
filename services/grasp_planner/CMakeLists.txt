# Grasp planner domain library (no DDS, no motion planner).
ece_library(ece_grasp_planner
  SOURCES
    grasp_model.cpp
    planner_config.cpp
    grasp_planner.cpp
    automaton_builder.cpp
    pddl_export.cpp
    bin_picking.cpp
    graph_environment.cpp
  HEADERS graph_environment.hpp grasp_planner.hpp grasp_model.hpp strategy_geometry.hpp config.hpp strategy.hpp pddl_export.hpp bin_picking.hpp
  PUBLIC_LIBS ece_core ece_ece_graph ece_hybrid_automaton ece_robot Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)

# Motion feasibility (check_motion): approach/slide phases as motion-planning requests,
# built with common/planning; the motion_planner process plans them.
ece_library(ece_grasp_motion
  SOURCES motion_feasibility.cpp
  HEADERS motion_feasibility.hpp
  PUBLIC_LIBS ece_grasp_planner ece_planning ece_robot)

# The service's wire adapter (GraspRequest, GraspPlan).
ece_library(ece_grasp_wire
  SOURCES wire.cpp
  HEADERS wire.hpp
  PUBLIC_LIBS ece_grasp_planner ece_convert)

# The test graphs (Fig. 6.14 tables and bins), for this folder's tests and tests/integration.
add_library(ece_grasp_test_graphs INTERFACE)
ece_include_interface(ece_grasp_test_graphs INTERFACE HEADERS test/test_graphs.hpp)
target_link_libraries(ece_grasp_test_graphs INTERFACE ece_grasp_planner)

ece_gtest(grasp_planner_test
  SOURCES
    test/grasp_model_test.cpp
    test/grasp_search_test.cpp
    test/automaton_builder_test.cpp
    test/pddl_export_test.cpp
  LIBS ece_grasp_planner ece_grasp_test_graphs
  LABELS unit)
ece_gtest(grasp_planner_wire_test
  SOURCES test/wire_test.cpp
  LIBS ece_grasp_wire ece_grasp_test_graphs
  LABELS unit)

# The shipped config/ under share/ece/config/grasp_planner, also for builds without the
# process (grasp_model_bench reads it).
ece_service_config(grasp_planner)

if(ECE_BUILD_TESTS)
  # Table 6.3 predicted from the grasp model alone (README.md "Grasp-success model").
  add_executable(grasp_model_bench bench/grasp_model_bench.cpp)
  target_link_libraries(grasp_model_bench PRIVATE ece_grasp_planner)
  ece_warnings(grasp_model_bench)
endif()

# The grasp_planner process: ece_grasp_planner_fastdds and ece_grasp_planner_cyclonedds.
if(TARGET ece_convert_planning AND TARGET ece_service_runner)
  ece_service(grasp_planner SOURCES main.cpp motion_client.cpp LIBS ece_grasp_motion ece_grasp_wire ece_convert_planning)

  # Integration: each vendor's test client against the other vendor's service process.
  ece_service_test(SERVICE grasp_planner SOURCES test/grasp_planner_service_test.cpp
    LIBS ece_grasp_wire ece_grasp_test_graphs DOMAIN_BASE 60 TIMEOUT 240)
  # check_motion's test also starts a motion_planner process of the client's vendor.
  # The hostile-input tests (issue 12) did not fit in the 10 ids of DOMAIN_BASE: 4 more
  # per client vendor from 150 (fastdds 150-153, cyclonedds 154-157).
  set(hostile_domain 150)
  foreach(client IN LISTS ECE_VENDORS)
    if(TARGET grasp_planner_service_test_${client}_client)
      target_compile_definitions(grasp_planner_service_test_${client}_client PRIVATE
        ECE_HOSTILE_DOMAIN_BASE=${hostile_domain})
    endif()
    math(EXPR hostile_domain "${hostile_domain} + 4")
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
    target_link_libraries(grasp_bench PRIVATE ece_grasp_wire ece_grasp_test_graphs ece_bus_fastdds ece_test_support)
    target_compile_definitions(grasp_bench PRIVATE
      ECE_GRASP_PLANNER_SERVICE="$<TARGET_FILE:ece_grasp_planner_fastdds>"
      ECE_MOTION_PLANNER_SERVICE="$<TARGET_FILE:ece_motion_planner_fastdds>")
    add_dependencies(grasp_bench ece_grasp_planner_fastdds ece_motion_planner_fastdds)
    ece_warnings(grasp_bench)
  endif()
endif()
