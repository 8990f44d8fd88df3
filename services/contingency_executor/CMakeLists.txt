# Contingency executor domain library (no DDS): runs approach policies and hybrid automata
# on a RobotInterface, switches evaluated by common/hybrid_automaton's HaModeMonitor.
ece_library(ece_contingency_executor
  SOURCES mode_program.cpp executor.cpp
  HEADERS robot_interface.hpp mode_program.hpp executor.hpp
  PUBLIC_LIBS ece_core ece_hybrid_automaton ece_policy ece_robot Eigen3::Eigen)

ece_gtest(contingency_executor_test
  SOURCES test/executor_test.cpp
  LIBS ece_contingency_executor yaml-cpp
  LABELS unit TIMEOUT 120)

# The service's wire adapter (ExecuteRequest/Result, events, commands, sensor messages).
if(TARGET ece_convert)
  ece_library(ece_contingency_executor_wire
    SOURCES wire.cpp
    HEADERS wire.hpp
    PUBLIC_LIBS ece_contingency_executor ece_convert_planning)
  ece_gtest(contingency_executor_wire_test
    SOURCES test/wire_test.cpp
    LIBS ece_contingency_executor_wire yaml-cpp
    LABELS unit)
endif()

# The contingency_executor process: ece_contingency_executor_fastdds / _cyclonedds.
if(TARGET ece_contingency_executor_wire AND TARGET ece_service_runner)
  ece_service(contingency_executor SOURCES main.cpp LIBS ece_contingency_executor_wire)
  ece_service_config(contingency_executor)

  # Integration: the process of one vendor, a test client and a fake robot peer of the other.
  # Domains 210-219: ece_service_test gives each client vendor 10 ids from DOMAIN_BASE; we
  # use 5 each (ECE_EXEC_DOMAIN: fastdds client 210-214, cyclonedds client 215-219).
  ece_service_test(SERVICE contingency_executor SOURCES test/contingency_executor_service_test.cpp
    LIBS ece_contingency_executor_wire yaml-cpp DOMAIN_BASE 210 TIMEOUT 180)
  set(exec_domain 210)
  foreach(client IN LISTS ECE_VENDORS)
    if(TARGET contingency_executor_service_test_${client}_client)
      target_compile_definitions(contingency_executor_service_test_${client}_client PRIVATE
        ECE_EXEC_DOMAIN=${exec_domain})
    endif()
    math(EXPR exec_domain "${exec_domain} + 5")
  endforeach()
endif()
