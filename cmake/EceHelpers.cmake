# Shared CMake helpers: warnings, tests, per-vendor services.

set(ECE_VENDORS fastdds cyclonedds)

function(ece_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
  if(ECE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# ece_data_link(NAME SOURCE_FOLDER): <build>/share/ece/NAME -> the source folder, so that the
# build tree finds its data where an install tree has it (common/core/paths.hpp).
function(ece_data_link name folder)
  set(link ${CMAKE_BINARY_DIR}/share/ece/${name})
  get_filename_component(parent ${link} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(IS_SYMLINK ${link} OR EXISTS ${link})
    file(REMOVE ${link})
  endif()
  get_filename_component(target ${folder} ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
  file(CREATE_LINK ${target} ${link} SYMBOLIC)
endfunction()

# ece_service_config(SERVICE): the folder's config/ is the service's default configuration,
# at share/ece/config/SERVICE in the build and the install tree.
function(ece_service_config service)
  ece_data_link(config/${service} ${CMAKE_CURRENT_SOURCE_DIR}/config)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/config/ DESTINATION ${ECE_DATA_SUBDIR}/config/${service})
endfunction()

# ece_include_interface(TARGET [HEADERS h.hpp ...] [INTERFACE])
# Each library's own include interface: its headers (default: every *.hpp of the current
# folder) are linked into <build>/include/<TARGET>/<folder>/, and only that directory goes
# on the include path of the library and of what links it. A target that does not link a
# library cannot include its headers, so the build enforces the layering (CONTRIBUTING.md).
function(ece_include_interface target)
  cmake_parse_arguments(A "INTERFACE" "" "HEADERS" ${ARGN})
  if(NOT A_HEADERS)
    file(GLOB A_HEADERS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  endif()
  file(RELATIVE_PATH folder ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(root ${CMAKE_BINARY_DIR}/include/${target})
  file(REMOVE_RECURSE ${root})
  foreach(h IN LISTS A_HEADERS)
    get_filename_component(dir ${root}/${folder}/${h} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${h} ${root}/${folder}/${h} SYMBOLIC)
  endforeach()
  if(A_INTERFACE)
    target_include_directories(${target} INTERFACE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
endfunction()

# ece_library(NAME SOURCES ... [HEADERS ...] PUBLIC_LIBS ... PRIVATE_LIBS ...)
# A domain library: built once, never links a DDS vendor. HEADERS: its include interface
# (default: every *.hpp of the folder; list them where a folder holds two libraries).
function(ece_library name)
  cmake_parse_arguments(A "" "" "SOURCES;HEADERS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  ece_include_interface(${name} HEADERS ${A_HEADERS})
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  ece_warnings(${name})
endfunction()

# ece_gtest(NAME SOURCES ... LIBS ... LABELS ... [TIMEOUT s])
# One gtest executable registered as one CTest test (gtest filters stay usable by hand).
# Besides what it links, a test sees the headers of its folder's test/ (shared test helpers).
function(ece_gtest name)
  if(NOT ECE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  file(GLOB test_headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/test/*.hpp)
  if(test_headers)
    ece_include_interface(${name} HEADERS ${test_headers})
  endif()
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

# ece_bench_smoke(NAME TARGET t EXPECT key ARGS ... [TIMEOUT s] [RUN_SERIAL])
# A benchmark's smoke test (label bench-smoke): runs TARGET with ARGS and fails unless it
# exits 0 and prints a JSON object with the key EXPECT (tests/bench/expect_json.cmake).
function(ece_bench_smoke name)
  cmake_parse_arguments(A "RUN_SERIAL" "TARGET;EXPECT;TIMEOUT" "ARGS" ${ARGN})
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:${A_TARGET}> "-DARGS=${A_ARGS}" "-DEXPECT=${A_EXPECT}"
            -P ${CMAKE_SOURCE_DIR}/tests/bench/expect_json.cmake)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS bench-smoke TIMEOUT ${A_TIMEOUT})
  if(A_RUN_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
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
    install(TARGETS ${exe} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endforeach()
endfunction()

# ece_service_test(SERVICE name SOURCES ... LIBS ... DOMAIN_BASE n [TIMEOUT s])
# Integration tests of a real service process against a client of the other vendor, both
# ways: <service>_service_test_<client vendor>_client runs with compile definitions
# ECE_SERVICE_BIN (the other vendor's ece_<service> binary), ECE_SERVICE_VENDOR,
# ECE_CLIENT_VENDOR and ECE_DOMAIN_BASE (10 domain ids per test binary from there).
function(ece_service_test)
  if(NOT ECE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(A "" "SERVICE;DOMAIN_BASE;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  set(domain_base ${A_DOMAIN_BASE})
  foreach(client IN LISTS ECE_VENDORS)
    foreach(other IN LISTS ECE_VENDORS)
      if(NOT other STREQUAL client)
        set(service_vendor ${other})
      endif()
    endforeach()
    set(test ${A_SERVICE}_service_test_${client}_client)
    ece_gtest(${test} SOURCES ${A_SOURCES} LIBS ${A_LIBS} ece_bus_${client} ece_test_support LABELS integration TIMEOUT ${A_TIMEOUT})
    target_compile_definitions(${test} PRIVATE
      ECE_SERVICE_BIN="$<TARGET_FILE:ece_${A_SERVICE}_${service_vendor}>"
      ECE_SERVICE_VENDOR="${service_vendor}" ECE_CLIENT_VENDOR="${client}" ECE_DOMAIN_BASE=${domain_base})
    add_dependencies(${test} ece_${A_SERVICE}_${service_vendor})
    math(EXPR domain_base "${domain_base} + 10")
  endforeach()
endfunction()
