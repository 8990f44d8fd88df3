# ece_perception: EC detection -> ECE graph (no DDS). PCL is confined to the detector's
# translation units (detector*.cpp) and pcd_io.cpp, and only the PCL components used, not
# PCL_LIBRARIES, which drags in VTK; OpenCV to depth_image.cpp and the tool's overlay.
# Object sizes come from ece_core's catalog: the production library does not link the
# simulated camera (ece_render); only the tests and perception_bench do, to render scenes.
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters search kdtree sample_consensus segmentation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

ece_library(ece_perception
  SOURCES detector.cpp detector_planes.cpp detector_support.cpp detector_walls.cpp detector_objects.cpp
          detector_known_bin.cpp config.cpp geometry.cpp graph_json.cpp depth_image.cpp pcd_header.cpp pcd_io.cpp
          point_labels.cpp evaluation.cpp
  PUBLIC_LIBS ece_core ece_ece_graph ece_pointcloud Eigen3::Eigen
  PRIVATE_LIBS pcl_common pcl_io pcl_filters pcl_search pcl_kdtree pcl_sample_consensus pcl_segmentation
               opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)
# PCL/OpenCV/Boost headers warn under -Wpedantic -Wshadow: include them as system headers.
target_include_directories(ece_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})

add_executable(ece_detect tools/ece_detect.cpp)
target_link_libraries(ece_detect PRIVATE ece_perception CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(ece_detect SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
ece_warnings(ece_detect)
install(TARGETS ece_detect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(ECE_BUILD_TESTS)
  add_executable(perception_bench tools/perception_bench.cpp)
  target_link_libraries(perception_bench PRIVATE ece_perception ece_render CLI11::CLI11 nlohmann_json::nlohmann_json)
  ece_warnings(perception_bench)
  # Accuracy on labelled real scans (mOSD labels).
  add_executable(perception_eval tools/perception_eval.cpp)
  target_link_libraries(perception_eval PRIVATE ece_perception CLI11::CLI11 nlohmann_json::nlohmann_json)
  ece_warnings(perception_eval)
endif()

ece_gtest(ece_perception_test
  SOURCES test/geometry_test.cpp test/detector_test.cpp test/input_test.cpp
  LIBS ece_perception ece_render
  LABELS unit)
ece_gtest(ece_perception_real_scans_test
  SOURCES test/real_scans_test.cpp
  LIBS ece_perception
  LABELS unit)
# PCD files: the checks before PCL, the loader, the real scans.
ece_gtest(ece_perception_pcd_test
  SOURCES test/pcd_test.cpp
  LIBS ece_perception
  LABELS unit)
# ece_detect run as a user runs it (bad files and flags exit 1, never a signal). The
# process helper lives in tests/support, absent from a domain-only build (ECE_ONLY).
if(ECE_ONLY STREQUAL "" OR "tests" IN_LIST ECE_ONLY)
  ece_gtest(ece_detect_test
    SOURCES test/ece_detect_test.cpp
    LIBS ece_test_support ece_perception
    LABELS unit TIMEOUT 120)
  if(TARGET ece_detect_test)
    target_compile_definitions(ece_detect_test PRIVATE ECE_DETECT_BIN="$<TARGET_FILE:ece_detect>")
    add_dependencies(ece_detect_test ece_detect)
  endif()
endif()
# The PCD fuzz driver (test/pcd_fuzz.cpp): a bounded, seeded mutation run over the bad
# cases, small good files and the real scans' headers; a crash or an exception fails it.
if(ECE_BUILD_TESTS)
  add_executable(pcd_fuzz test/pcd_fuzz.cpp)
  target_link_libraries(pcd_fuzz PRIVATE ece_perception)
  ece_include_interface(pcd_fuzz HEADERS test/pcd_test_files.hpp)
  ece_warnings(pcd_fuzz)
  file(GLOB pcd_seeds ${ECE_SHARED_DIR}/data/pointclouds/*.pcd ${ECE_SHARED_DIR}/data/pointclouds/mosd-learn/learn0.pcd)
  add_test(NAME pcd_fuzz COMMAND pcd_fuzz --seconds 20 --iterations 1000000 ${pcd_seeds})
  set_tests_properties(pcd_fuzz PROPERTIES LABELS fuzz TIMEOUT 120)
endif()
# The same source as a libFuzzer target, with the checks and the loader instrumented
# (README "Fuzzing"). PCL itself is not instrumented.
if(ECE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ECE_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_executable(pcd_fuzz_libfuzzer test/pcd_fuzz.cpp pcd_header.cpp pcd_io.cpp)
  target_compile_definitions(pcd_fuzz_libfuzzer PRIVATE ECE_LIBFUZZER)
  target_compile_options(pcd_fuzz_libfuzzer PRIVATE -fsanitize=fuzzer,address)
  target_link_options(pcd_fuzz_libfuzzer PRIVATE -fsanitize=fuzzer,address)
  target_include_directories(pcd_fuzz_libfuzzer PRIVATE $<TARGET_PROPERTY:ece_perception,INTERFACE_INCLUDE_DIRECTORIES>)
  target_include_directories(pcd_fuzz_libfuzzer SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  ece_include_interface(pcd_fuzz_libfuzzer HEADERS test/pcd_test_files.hpp)
  target_link_libraries(pcd_fuzz_libfuzzer PRIVATE ece_core ece_pointcloud ece_ece_graph pcl_common pcl_io)
endif()
# 100 rendered scenes take a few seconds: cheap enough for the unit run as well.
ece_gtest(ece_perception_accuracy_test
  SOURCES test/accuracy_test.cpp
  LIBS ece_perception ece_render
  LABELS unit integration
  TIMEOUT 600)

# The perception process (one executable per DDS vendor). Guarded so that a domain-only
# build (ECE_ONLY without common/bus, common/service, common/convert) still configures.
if(TARGET ece_service_runner AND TARGET ece_convert)
  ece_service(perception SOURCES main.cpp LIBS ece_perception ece_convert)
  ece_service_config(perception)
  # Integration: each vendor's test client against the other vendor's service process.
  ece_service_test(SERVICE perception SOURCES test/perception_service_test.cpp
    LIBS ece_render ece_convert DOMAIN_BASE 160 TIMEOUT 120)
endif()
