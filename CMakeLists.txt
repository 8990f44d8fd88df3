cmake_minimum_required(VERSION 3.22)
project(ece VERSION 0.1.0 LANGUAGES C CXX)

# One build for everything: shared domain libraries are built once, the thin bus
# layer and every service executable once per DDS vendor (suffix _fastdds / _cyclonedds).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(ECE_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(ECE_BUILD_TESTS "Build tests and benchmarks" ON)
option(ECE_FUZZ "Build libFuzzer targets (needs clang: -DCMAKE_CXX_COMPILER=clang++-14)" OFF)
# Development aid: build only some top-level folders (e.g. "common/ece_graph;services/grasp_planner").
# Empty (the default) builds everything.
set(ECE_ONLY "" CACHE STRING "Semicolon list of source folders to build; empty builds all")
set(ECE_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared/ folder with data/ and reference/")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(EceHelpers)
include(GNUInstallDirs)

# The build tree has the layout of an install tree (common/core/paths.hpp): executables in
# bin/, data in share/ece/, so binaries find their data relative to themselves and bake in
# no source path.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(ECE_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/ece)
ece_data_link(dds deploy/dds)
ece_data_link(scenes deploy/scenes)
ece_data_link(camera_scenes common/render/scenes)
ece_data_link(idl idl)

enable_testing()
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
if(ECE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Order matters: libraries before their users (a library links only folders above it; the
# layering test tests/unit/check_layering.cmake fails on an include the other way).
set(ECE_FOLDERS
  idl
  common/core
  common/mcap
  common/foxglove
  common/foxglove_ws
  common/ece_graph
  common/pointcloud
  common/render
  common/hybrid_automaton
  common/vis
  common/robot
  common/belief
  common/policy
  common/planning
  common/convert
  common/idl
  common/bus
  common/service
  services/perception
  services/motion_planner
  services/grasp_planner
  services/simulator
  services/contingency_executor
  services/task_manager
  services/logger
  tools
  tests)

foreach(folder IN LISTS ECE_FOLDERS)
  if(EXISTS "${CMAKE_SOURCE_DIR}/${folder}/CMakeLists.txt")
    if(ECE_ONLY STREQUAL "" OR folder IN_LIST ECE_ONLY)
      add_subdirectory(${folder})
    endif()
  endif()
endforeach()

# Data every installed binary looks up under <prefix>/share/ece (service configs are
# installed by their folders).
install(DIRECTORY deploy/dds/ DESTINATION ${ECE_DATA_SUBDIR}/dds)
install(DIRECTORY deploy/scenes/ DESTINATION ${ECE_DATA_SUBDIR}/scenes)
install(DIRECTORY common/render/scenes/ DESTINATION ${ECE_DATA_SUBDIR}/camera_scenes)
install(DIRECTORY idl/ DESTINATION ${ECE_DATA_SUBDIR}/idl FILES_MATCHING PATTERN "*.idl")
