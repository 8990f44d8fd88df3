find_package(ompl REQUIRED)

# The planners (OMPL, FCL). Requests, parameters and scenes come from common/planning.
ece_library(ece_motion_planner
  SOURCES acceptance.cpp actions.cpp planner.cpp belief_tree_planner.cpp registry.cpp wavefront.cpp cerrt.cpp ceet.cpp concerrt.cpp rrt_connect.cpp ompl_rrt_connect.cpp
          motion_planner.cpp
  PUBLIC_LIBS ece_planning ece_policy ece_belief ece_robot Eigen3::Eigen
  PRIVATE_LIBS ${OMPL_LIBRARIES})
target_include_directories(ece_motion_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})

if(ECE_BUILD_TESTS)
  add_executable(planner_bench bench/planner_bench.cpp)
  target_link_libraries(planner_bench PRIVATE ece_motion_planner CLI11::CLI11 nlohmann_json::nlohmann_json)
  ece_warnings(planner_bench)
  # One box-localization policy replayed against a moved box (thesis Fig. 4.10), and a
  # --displace that names no obstacle of the scene.
  add_test(NAME bench_smoke_planner_bench_displaced
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:planner_bench>
            "-DARGS=--scene;box-localization;--planner;concerrt;--time-limit;20;--validate;10;--exact-start;--displace;box=0.04,0,0"
            "-DEXPECT=displaced" -P ${CMAKE_SOURCE_DIR}/tests/bench/expect_json.cmake)
  # Replays under model mismatch: the motion noise 1.5 and 2 times the planned one.
  add_test(NAME bench_smoke_planner_bench_mismatch
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:planner_bench>
            "-DARGS=--scene;grasping-pomdp;--planner;ceet_b;--time-limit;20;--validate;20;--noise-factor;1.5;--noise-factor;2"
            "-DEXPECT=mismatch" -P ${CMAKE_SOURCE_DIR}/tests/bench/expect_json.cmake)
  add_test(NAME bench_smoke_planner_bench_bad_displace
    COMMAND planner_bench --scene box-localization --planner concerrt --validate 10 --displace lid=0,0,0)
  set_tests_properties(bench_smoke_planner_bench_displaced bench_smoke_planner_bench_bad_displace
    bench_smoke_planner_bench_mismatch PROPERTIES LABELS bench-smoke TIMEOUT 120)
  set_tests_properties(bench_smoke_planner_bench_bad_displace PROPERTIES
    PASS_REGULAR_EXPRESSION "--displace 'lid=0,0,0': scene box-localization has no obstacle 'lid' \\(obstacles: box\\)")
endif()

ece_gtest(ece_motion_planner_test
  SOURCES test/acceptance_test.cpp test/actions_test.cpp test/planners_test.cpp
  LIBS ece_motion_planner
  LABELS unit TIMEOUT 120)

# The wire adapter (common/convert/planning) against real plans of this library.
ece_gtest(motion_planner_wire_test
  SOURCES test/wire_test.cpp
  LIBS ece_motion_planner ece_convert_planning
  LABELS unit TIMEOUT 120)

# The motion_planner process: ece_motion_planner_fastdds and ece_motion_planner_cyclonedds.
# Needs the wire side (common/convert, common/bus, common/service); a domain-only build
# (ECE_ONLY without those folders) still builds and tests the library above.
if(TARGET ece_convert_planning AND TARGET ece_service_runner)
  ece_service(motion_planner SOURCES main.cpp LIBS ece_motion_planner ece_convert_planning)
  ece_service_config(motion_planner)

  # Integration: each vendor's test client against the other vendor's service process.
  ece_service_test(SERVICE motion_planner SOURCES test/motion_planner_service_test.cpp
    LIBS ece_motion_planner ece_convert_planning DOMAIN_BASE 80 TIMEOUT 120)
endif()
