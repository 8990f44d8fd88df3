#pragma once
// Schema data for Foxglove's visualization messages, compiled from proto/foxglove/*.proto by
// Debian's protoc (README.md says which schemas and why).
//
//   foxglove::SceneUpdate u = ...;                                    // generated: "foxglove/SceneUpdate.pb.h"
//   Bytes schema = fileDescriptorSet(foxglove::SceneUpdate::descriptor());
//   mcap::Schema s{1, "foxglove.SceneUpdate", "protobuf", schema};    // the MCAP schema record
//   Result<Bytes> r = fileDescriptorSet("foxglove.PointCloud");       // by name, from what is compiled
//
// MCAP's `protobuf` schema encoding and the Foxglove WebSocket protocol both carry a schema
// as a binary google.protobuf.FileDescriptorSet that holds the message's file and every file
// it imports, so that a reader can build the message without any file of its own.
//
// The generated types live in the namespace ::foxglove (the proto package Foxglove requires);
// inside ece::foxglove write them as ::foxglove::SceneUpdate.
#include "common/core/result.hpp"

#include <google/protobuf/descriptor.h>

#include <cstdint>
#include <string_view>
#include <vector>

namespace ece::foxglove {

// Schema and message bytes, the type ece::mcap::Bytes also is.
using Bytes = std::vector<std::uint8_t>;

// The serialized FileDescriptorSet of message's file and all its transitive imports, each file
// once, every file after the files it imports (google/protobuf/timestamp.proto before
// foxglove/SceneEntity.proto before foxglove/SceneUpdate.proto). The same message gives the
// same bytes. message must not be null (ece::Error otherwise: a programming error).
Bytes fileDescriptorSet(const google::protobuf::Descriptor* message);

// The same for a message compiled into this library, by full name ("foxglove.SceneUpdate");
// fails naming the message when there is none of that name.
Result<Bytes> fileDescriptorSet(std::string_view message_full_name);

// Every file of proto/foxglove compiled into this library ("foxglove/Color.proto", ...), in
// name order. Calling it also guarantees that all of them are linked into the program (and so
// are in the generated descriptor pool), not only those whose types the program names.
const std::vector<const google::protobuf::FileDescriptor*>& compiledFiles();

}  // namespace ece::foxglove
