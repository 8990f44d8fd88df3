# ece_foxglove_proto_generated: the C++ that Debian's protoc generates from foxglove/*.proto,
# into the build tree (never committed). This folder is the proto root: protobuf_generate
# (CMake 3.25) names each file relative to the current source folder, so calling it here
# makes the files "foxglove/X.proto", the names their imports use and Foxglove expects.
# Generated code is not ours: it is compiled without the project's warning flags, and its
# headers are system headers for the code that includes them.
add_library(ece_foxglove_proto_generated OBJECT ${ECE_FOXGLOVE_PROTOS})
protobuf_generate(TARGET ece_foxglove_proto_generated LANGUAGE cpp
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(ece_foxglove_proto_generated SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ece_foxglove_proto_generated PUBLIC protobuf::libprotobuf)
set_target_properties(ece_foxglove_proto_generated PROPERTIES POSITION_INDEPENDENT_CODE ON)
