# Shared CMake helpers: warnings, tests, per-vendor services.

set(ECE_VENDORS fastdds cyclonedds)

function(ece_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  if(ECE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ece_library(NAME SOURCES ... PUBLIC_LIBS ... PRIVATE_LIBS ...)
# A domain library: built once, never links a DDS vendor.
function(ece_library name)
  cmake_parse_arguments(A "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  ece_warnings(${name})
endfunction()

# ece_gtest(NAME SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
# One gtest executable registered as one CTest test (gtest filters stay usable by hand).
function(ece_gtest name)
  if(NOT ECE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    ECE_SHARED_DIR="${ECE_SHARED_DIR}" ECE_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ECE_BINARY_DIR="${CMAKE_BINARY_DIR}")
  ece_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT})
endfunction()

# ece_service(NAME SOURCES ... LIBS ...)
# Builds ece_<NAME>_fastdds and ece_<NAME>_cyclonedds from the same sources; each links
# only its vendor's bus backend.
function(ece_service name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  foreach(vendor IN LISTS ECE_VENDORS)
    set(exe ece_${name}_${vendor})
    add_executable(${exe} ${A_SOURCES})
    # The runner references the bus API; the vendor library after it resolves it.
    target_link_libraries(${exe} PRIVATE ${A_LIBS} ece_service_runner ece_bus_${vendor})
    ece_warnings(${exe})
  endforeach()
endfunction()
