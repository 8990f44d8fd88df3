# Task manager domain library (no DDS): the order state machine, its configuration and the
# drop-off automata.
ece_library(ece_task_manager
  SOURCES task_manager.cpp task_config.cpp drop_off.cpp
  HEADERS task_manager.hpp task_config.hpp drop_off.hpp
  PUBLIC_LIBS ece_core ece_ece_graph ece_hybrid_automaton Eigen3::Eigen yaml-cpp)

# The wire adapter (TaskOrder, TaskStatus, GraspRequest/GraspPlan, ExecuteRequest/Result,
# HeldObjects).
ece_library(ece_task_manager_wire
  SOURCES wire.cpp
  HEADERS wire.hpp
  PUBLIC_LIBS ece_task_manager ece_convert)

ece_gtest(task_manager_test
  SOURCES test/task_manager_test.cpp test/drop_off_test.cpp test/task_config_test.cpp
  LIBS ece_task_manager
  LABELS unit)
ece_gtest(task_manager_wire_test
  SOURCES test/wire_test.cpp
  LIBS ece_task_manager_wire
  LABELS unit)

# The task_manager process: ece_task_manager_fastdds and ece_task_manager_cyclonedds.
if(TARGET ece_service_runner)
  ece_service(task_manager SOURCES main.cpp LIBS ece_task_manager_wire)
  ece_service_config(task_manager)
  # Each vendor's test client (with fake peers) against the other vendor's process;
  # domains 220-229.
  ece_service_test(SERVICE task_manager SOURCES test/task_manager_service_test.cpp
    LIBS ece_task_manager_wire DOMAIN_BASE 220 TIMEOUT 240)
  # ece_service_test spaces its binaries 10 ids apart; ours are 220-229 in all, so each
  # client vendor gets 5 (fastdds 220-224, cyclonedds 225-229).
  set(task_domain 220)
  foreach(client IN LISTS ECE_VENDORS)
    if(TARGET task_manager_service_test_${client}_client)
      target_compile_definitions(task_manager_service_test_${client}_client PRIVATE ECE_TASK_DOMAIN_BASE=${task_domain})
    endif()
    math(EXPR task_domain "${task_domain} + 5")
  endforeach()
endif()
