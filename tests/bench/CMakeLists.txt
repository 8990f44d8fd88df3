# Benchmarks print JSON; BENCHMARKS.md records their figures. bench-smoke tests only check
# that they run end to end and produce well-formed output on tiny inputs.
add_executable(bench_peer_fastdds bench_peer.cpp)
target_compile_definitions(bench_peer_fastdds PRIVATE ECE_BENCH_FASTDDS)
target_link_libraries(bench_peer_fastdds PRIVATE ece_bus_fastdds ece_bench_fastdds_types fastrtps CLI11::CLI11)
add_executable(bench_peer_cyclonedds bench_peer.cpp)
target_link_libraries(bench_peer_cyclonedds PRIVATE ece_bus_cyclonedds ece_msgs_c CLI11::CLI11)
add_executable(bus_bench bus_bench.cpp)
target_link_libraries(bus_bench PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(t bench_peer_fastdds bench_peer_cyclonedds bus_bench)
  ece_warnings(${t})
  set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()

ece_bench_smoke(bench_smoke_bus_bench_mixed TARGET bus_bench EXPECT overhead_ratio
  ARGS --pub fastdds --sub cyclonedds --size 1000 --iterations 40)

# The closed loop's reaction time through the five service processes (domain 145 by default);
# only where those services are built (ECE_ONLY may leave them out).
if(TARGET ece_simulator_fastdds AND TARGET ece_task_manager_fastdds)
  add_executable(e2e_bench e2e_bench.cpp)
  target_link_libraries(e2e_bench PRIVATE ece_bus_fastdds ece_test_support CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(e2e_bench PRIVATE ECE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ECE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  ece_warnings(e2e_bench)
  set_target_properties(e2e_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(e2e_bench ece_simulator_fastdds ece_perception_fastdds ece_grasp_planner_fastdds
    ece_contingency_executor_fastdds ece_task_manager_fastdds)
  ece_bench_smoke(bench_smoke_e2e_bench TARGET e2e_bench EXPECT summary TIMEOUT 600 RUN_SERIAL
    ARGS --runs 2 --domain 146 --timeout 240 --summary-only)
endif()
