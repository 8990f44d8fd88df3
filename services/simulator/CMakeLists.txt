find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)

# Simulator domain library (no DDS): arm, contact/F-T model, scene, pile outcomes, faults.
ece_library(ece_simulator
  SOURCES simulator.cpp config.cpp contact_model.cpp sim_scene.cpp pile_model.cpp
  HEADERS simulator.hpp contact_model.hpp sim_scene.hpp pile_model.hpp
  PUBLIC_LIBS ece_core ece_robot ece_render Eigen3::Eigen yaml-cpp
  PRIVATE_LIBS fcl ${urdfdom_LIBRARIES})
target_include_directories(ece_simulator SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})

ece_gtest(simulator_test
  SOURCES test/simulator_test.cpp test/pile_model_test.cpp test/scene_test.cpp
  LIBS ece_simulator
  LABELS unit TIMEOUT 120)

# The simulator process: ece_simulator_fastdds and ece_simulator_cyclonedds.
if(TARGET ece_convert AND TARGET ece_service_runner)
  ece_service(simulator SOURCES main.cpp LIBS ece_simulator ece_convert_planning)
  ece_service_config(simulator)
  # Integration: each vendor's test client against the other vendor's process (domains 200-219).
  ece_service_test(SERVICE simulator SOURCES test/simulator_service_test.cpp
    LIBS ece_simulator ece_convert DOMAIN_BASE 200 TIMEOUT 180)
endif()
