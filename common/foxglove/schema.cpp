// FileDescriptorSet building for Foxglove schemas: see schema.hpp.
#include "common/foxglove/schema.hpp"

#include <google/protobuf/descriptor.pb.h>

#include <set>
#include <string>

namespace ece::foxglove {

namespace {

namespace pb = google::protobuf;

// Depth-first, imports before the importing file: the order a DescriptorPool can build in.
void addWithImports(const pb::FileDescriptor* file, std::set<const pb::FileDescriptor*>& done,
                    pb::FileDescriptorSet& set) {
  if (!done.insert(file).second) return;
  for (int i = 0; i < file->dependency_count(); ++i) addWithImports(file->dependency(i), done, set);
  file->CopyTo(set.add_file());
}

}  // namespace

Bytes fileDescriptorSet(const pb::Descriptor* message) {
  if (message == nullptr) throw Error("fileDescriptorSet: the message descriptor is null");
  pb::FileDescriptorSet set;
  std::set<const pb::FileDescriptor*> done;
  addWithImports(message->file(), done, set);
  Bytes bytes(set.ByteSizeLong());
  // No map fields in descriptor.proto: the serialization is deterministic without asking.
  if (!bytes.empty() && !set.SerializeToArray(bytes.data(), static_cast<int>(bytes.size()))) {
    throw Error("fileDescriptorSet(" + message->full_name() + "): serialization failed");
  }
  return bytes;
}

Result<Bytes> fileDescriptorSet(std::string_view message_full_name) {
  compiledFiles();  // links every compiled file, so that the generated pool knows it
  const std::string name(message_full_name);
  const pb::Descriptor* d = pb::DescriptorPool::generated_pool()->FindMessageTypeByName(name);
  if (d == nullptr) {
    return Result<Bytes>::fail("'" + name + "': no such message among the compiled schemas (common/foxglove/proto)");
  }
  return Result<Bytes>::ok(fileDescriptorSet(d));
}

}  // namespace ece::foxglove
