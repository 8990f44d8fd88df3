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
  # Free area, less-relevant area and surfaces of a 2-DOF scene (thesis Sec. 3.3.1, Fig. 3.7).
  add_executable(scene_stats bench/scene_stats.cpp)
  target_link_libraries(scene_stats PRIVATE ece_motion_planner CLI11::CLI11 nlohmann_json::nlohmann_json)
  ece_warnings(scene_stats)
  # One box-localization policy replayed against a moved box (thesis Fig. 4.10), and a
  # --displace that names no obstacle of the scene.
  ece_bench_smoke(bench_smoke_planner_bench_displaced TARGET planner_bench EXPECT displaced
    ARGS --scene box-localization --planner concerrt --time-limit 20 --validate 10 --exact-start --displace box=0.04,0,0)
  # Replays under model mismatch: the motion noise 1.5 and 2 times the planned one.
  ece_bench_smoke(bench_smoke_planner_bench_mismatch TARGET planner_bench EXPECT mismatch
    ARGS --scene grasping-pomdp --planner ceet_b --time-limit 20 --validate 20 --noise-factor 1.5 --noise-factor 2)
  add_test(NAME bench_smoke_planner_bench_bad_displace
    COMMAND planner_bench --scene box-localization --planner concerrt --validate 10 --displace lid=0,0,0)
  # The *-thesis scenes keep thesis Sec. 3.3.1's proportions (less-relevant free area 13 % and
  # 81 %, less-relevant / all surfaces 3/21 and 32/51): fails when the scene or the measure
  # drifts by more than 2 percentage points or a surface count changes.
  add_test(NAME bench_smoke_scene_stats_maze_thesis
    COMMAND scene_stats --scene grasping-maze-thesis --expect-fraction 0.13 --fraction-tolerance 0.02
            --expect-surfaces 21 --expect-less-relevant-surfaces 3)
  add_test(NAME bench_smoke_scene_stats_large_maze_thesis
    COMMAND scene_stats --scene grasping-large-maze-thesis --expect-fraction 0.81 --fraction-tolerance 0.02
            --expect-surfaces 51 --expect-less-relevant-surfaces 32)
  # The grasping POMDP: everything relevant (thesis: 0 % and 0/5).
  add_test(NAME bench_smoke_scene_stats_pomdp
    COMMAND scene_stats --scene grasping-pomdp --expect-fraction 0 --fraction-tolerance 0.02
            --expect-surfaces 5 --expect-less-relevant-surfaces 0)
  # The thesis' experiments script (bench/experiments): Fig. 3.11's traced run end to end
  # (trace, plot, holds / does-not report) published into a BENCHMARKS.md with its block;
  # Fig. 3.7 at one run per setup, two at a time (every row of the table, in order, and the
  # target table); bad arguments named.
  add_test(NAME bench_smoke_experiments_fig3_11
    COMMAND bash -c "rm -rf \"$0\" && mkdir -p \"$0/pub\" && printf '# B\\n<!-- experiments fig3.11 -->\\nold\\n<!-- /experiments fig3.11 -->\\ntail\\n' > \"$0/pub/BENCHMARKS.md\" && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/experiments fig3.11 --out \"$0\" --bench $<TARGET_FILE:planner_bench> --publish \"$0/pub/BENCHMARKS.md\" && test -s \"$0/fig3.11.png\" && grep -qF 'depends on sphere sizes\": **' \"$0/results.md\" && test -s \"$0/pub/services/motion_planner/bench/thesis-fig3.11.png\" && grep -qF 'depends on sphere sizes\": **' \"$0/pub/BENCHMARKS.md\" && grep -qE ' planner runs? in ' \"$0/pub/BENCHMARKS.md\" && ! grep -qx old \"$0/pub/BENCHMARKS.md\" && grep -qx tail \"$0/pub/BENCHMARKS.md\""
            ${CMAKE_CURRENT_BINARY_DIR}/experiments-smoke)
  add_test(NAME bench_smoke_experiments_fig3_7_jobs
    COMMAND bash -c "rm -rf \"$0\" && /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/experiments fig3.7 --runs 1 --budget 1 --validate 5 --jobs 2 --out \"$0\" --bench $<TARGET_FILE:planner_bench> && test -s \"$0/fig3.7.png\" && test $(grep -c '^{' \"$0/runs.jsonl\") -eq 60 && grep -E '^[|] grasping[^|]*[|][^|]*[|] (thesis|checked|ours) [|]' \"$0/results.md\" | cut -d'|' -f2-4 | tr -d ' ' | paste -sd, | grep -qx 'grasping-pomdp|CERRT|thesis,grasping-pomdp|CERRT|checked,grasping-pomdp|CERRT|ours,grasping-pomdp|CET|thesis,.*grasping-large-maze-thesis|CEET_b|ours' && grep -qF '| ours at least as fast |' \"$0/results.md\""
            ${CMAKE_CURRENT_BINARY_DIR}/experiments-smoke-jobs)
  add_test(NAME bench_smoke_experiments_bad_runs
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/experiments fig3.7 --runs 0
            --bench $<TARGET_FILE:planner_bench>)
  set_tests_properties(bench_smoke_experiments_bad_runs PROPERTIES
    PASS_REGULAR_EXPRESSION "--runs must be >= 1")
  add_test(NAME bench_smoke_experiments_bad_publish
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/experiments fig3.11
            --publish ${CMAKE_CURRENT_SOURCE_DIR}/README.md --bench $<TARGET_FILE:planner_bench>)
  set_tests_properties(bench_smoke_experiments_bad_publish PROPERTIES
    PASS_REGULAR_EXPRESSION "README.md: needs one <!-- experiments fig3.11 --> ... <!-- /experiments fig3.11 --> block for fig3.11")
  set_tests_properties(bench_smoke_experiments_fig3_11 bench_smoke_experiments_fig3_7_jobs
    bench_smoke_experiments_bad_runs bench_smoke_experiments_bad_publish PROPERTIES LABELS bench-smoke TIMEOUT 300)
  set_tests_properties(bench_smoke_planner_bench_bad_displace bench_smoke_scene_stats_maze_thesis
    bench_smoke_scene_stats_large_maze_thesis bench_smoke_scene_stats_pomdp PROPERTIES LABELS bench-smoke TIMEOUT 120)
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
