# Built once; resolves the bus API from whichever ece_bus_<vendor> an executable links after it.
add_library(ece_service_runner STATIC runner.cpp config.cpp health_throttle.cpp)
ece_include_interface(ece_service_runner)
target_link_libraries(ece_service_runner PUBLIC ece_bus_api yaml-cpp spdlog::spdlog CLI11::CLI11 Threads::Threads)
ece_warnings(ece_service_runner)
target_compile_definitions(ece_service_runner PRIVATE ECE_VERSION="${PROJECT_VERSION}")
