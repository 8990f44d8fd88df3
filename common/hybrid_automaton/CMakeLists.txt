find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)

ece_library(ece_hybrid_automaton
  SOURCES hybrid_automaton.cpp evaluator.cpp soma_conventions.cpp
  PUBLIC_LIBS ece_core Eigen3::Eigen yaml-cpp
  PRIVATE_LIBS PkgConfig::TINYXML2)

ece_gtest(hybrid_automaton_test
  SOURCES test/hybrid_automaton_test.cpp test/evaluator_test.cpp test/soma_conventions_test.cpp
  LIBS ece_hybrid_automaton PkgConfig::TINYXML2
  LABELS unit)
