# The IDL is the single source of truth for the wire. Both generators run at build time;
# nothing generated is committed.
#   ece_msgs    fastddsgen's C++ classes (+ fastcdr): the message types every service uses,
#               with either vendor (the bus moves their CDR bytes).
#   ece_msgs_c  idlc's C types and topic descriptors: used by tests that play a partner
#               written against Cyclone's native C API.

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_program(IDLC idlc REQUIRED)

set(ECE_IDL_FILES Common ros2 EceGraph Planning Grasp Execution Task Health Bench)
set(fast_dir ${CMAKE_BINARY_DIR}/gen/fastdds/ece/msg)
set(cyc_dir ${CMAKE_BINARY_DIR}/gen/cyclonedds/ece/msg_c)
file(MAKE_DIRECTORY ${fast_dir} ${cyc_dir})

set(idl_paths)
set(fast_outputs)
set(cyc_outputs)
foreach(f IN LISTS ECE_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${f}.idl)
  list(APPEND fast_outputs ${fast_dir}/${f}.cxx ${fast_dir}/${f}.h ${fast_dir}/${f}PubSubTypes.cxx)
  list(APPEND cyc_outputs ${cyc_dir}/${f}.c ${cyc_dir}/${f}.h)
endforeach()

# -cs: case-sensitive identifiers, so `Header header` is accepted. One call for all files
# (the JVM start dominates). PubSubTypes files are produced but not compiled: the bus has
# its own type support that carries CDR bytes.
add_custom_command(
  OUTPUT ${fast_outputs}
  COMMAND ${FASTDDSGEN} -cs -replace -d ${fast_dir} ${idl_paths}
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: C++ message types"
  VERBATIM)

set(cyc_cmds)
foreach(f IN LISTS ECE_IDL_FILES)
  list(APPEND cyc_cmds COMMAND ${IDLC} -I ${CMAKE_CURRENT_SOURCE_DIR} -o ${cyc_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${f}.idl)
endforeach()
add_custom_command(
  OUTPUT ${cyc_outputs}
  ${cyc_cmds}
  DEPENDS ${idl_paths}
  COMMENT "idlc: C message types and descriptors"
  VERBATIM)

set(fast_sources)
foreach(f IN LISTS ECE_IDL_FILES)
  list(APPEND fast_sources ${fast_dir}/${f}.cxx)
endforeach()
add_library(ece_msgs STATIC ${fast_sources})
target_include_directories(ece_msgs SYSTEM PUBLIC ${CMAKE_BINARY_DIR}/gen/fastdds)
target_link_libraries(ece_msgs PUBLIC fastcdr)
set_target_properties(ece_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(cyc_sources)
foreach(f IN LISTS ECE_IDL_FILES)
  list(APPEND cyc_sources ${cyc_dir}/${f}.c)
endforeach()
add_library(ece_msgs_c STATIC ${cyc_sources})
target_include_directories(ece_msgs_c SYSTEM PUBLIC ${CMAKE_BINARY_DIR}/gen/cyclonedds)
target_link_libraries(ece_msgs_c PUBLIC CycloneDDS::ddsc)

# The IDL text is also read at run time (ece topic echo/pub, logger schemas), from
# share/ece/idl (ece::dataPath("idl")).

# Fast DDS's own type support for the bench probe: bus_bench's "raw" baseline uses the
# vendor API directly, as a user without our bus would.
add_library(ece_bench_fastdds_types STATIC ${fast_dir}/BenchPubSubTypes.cxx)
target_link_libraries(ece_bench_fastdds_types PUBLIC ece_msgs fastrtps)
set_source_files_properties(${fast_dir}/BenchPubSubTypes.cxx PROPERTIES GENERATED TRUE)
