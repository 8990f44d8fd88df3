// foxglove_descriptor_dump: writes the descriptors compiled into ece_foxglove_proto as JSON,
// for the third-party check (CTest foxglove_schemas_match, tests/node/foxglove_schemas_check.mjs),
// so that it compares what protoc made of our .proto files, not the text.
//
//   foxglove_descriptor_dump [OUT.json]      (no argument: stdout)
//
// {"protobuf_version": "3.21.12", "files": [{"name": "foxglove/LinePrimitive.proto",
//   "package": "foxglove", "syntax": "proto3", "dependencies": ["foxglove/Color.proto", ...],
//   "messages": [{"name": "foxglove.LinePrimitive", "nested_messages": 0, "oneofs": 0,
//     "fields": [{"name": "type", "number": 1, "type": "enum",
//                 "type_name": "foxglove.LinePrimitive.Type", "repeated": false, "optional": false}, ...],
//     "enums": [{"name": "Type", "full_name": "foxglove.LinePrimitive.Type",
//                "values": [{"name": "LINE_STRIP", "number": 0}, ...]}]}],
//   "enums": []}]}
// "type" is protobuf's name of the field type (double, fixed32, string, message, enum, ...);
// "optional" is proto3's `optional` keyword (explicit presence).
#include "common/foxglove/schema.hpp"

#include <google/protobuf/stubs/common.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace pb = google::protobuf;
using nlohmann::json;

namespace {

json enumJson(const pb::EnumDescriptor* e) {
  json values = json::array();
  for (int i = 0; i < e->value_count(); ++i) values.push_back({{"name", e->value(i)->name()}, {"number", e->value(i)->number()}});
  return {{"name", e->name()}, {"full_name", e->full_name()}, {"values", values}};
}

json fieldJson(const pb::FieldDescriptor* f) {
  std::string type_name;
  if (f->message_type() != nullptr) type_name = f->message_type()->full_name();
  if (f->enum_type() != nullptr) type_name = f->enum_type()->full_name();
  return {{"name", f->name()},
          {"number", f->number()},
          {"type", f->type_name()},
          {"type_name", type_name},
          {"repeated", f->is_repeated()},
          {"optional", f->has_optional_keyword()}};
}

json messageJson(const pb::Descriptor* d) {
  json fields = json::array();
  for (int i = 0; i < d->field_count(); ++i) fields.push_back(fieldJson(d->field(i)));
  json enums = json::array();
  for (int i = 0; i < d->enum_type_count(); ++i) enums.push_back(enumJson(d->enum_type(i)));
  return {{"name", d->full_name()},
          {"nested_messages", d->nested_type_count()},
          {"oneofs", d->real_oneof_decl_count()},
          {"fields", fields},
          {"enums", enums}};
}

json fileJson(const pb::FileDescriptor* file) {
  json deps = json::array();
  for (int i = 0; i < file->dependency_count(); ++i) deps.push_back(file->dependency(i)->name());
  json messages = json::array();
  for (int i = 0; i < file->message_type_count(); ++i) messages.push_back(messageJson(file->message_type(i)));
  json enums = json::array();
  for (int i = 0; i < file->enum_type_count(); ++i) enums.push_back(enumJson(file->enum_type(i)));
  return {{"name", file->name()},
          {"package", file->package()},
          {"syntax", pb::FileDescriptor::SyntaxName(file->syntax())},
          {"dependencies", deps},
          {"messages", messages},
          {"enums", enums}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) {
    std::cerr << "usage: foxglove_descriptor_dump [OUT.json]\n";
    return 2;
  }
  json out;
  out["protobuf_version"] = pb::internal::VersionString(GOOGLE_PROTOBUF_VERSION);
  out["files"] = json::array();
  for (const pb::FileDescriptor* file : ece::foxglove::compiledFiles()) out["files"].push_back(fileJson(file));
  const std::string text = out.dump(1) + "\n";
  if (argc == 1) {
    std::cout << text;
    return std::cout ? 0 : 1;
  }
  std::ofstream f(argv[1], std::ios::trunc);
  f << text;
  if (!f.flush()) {
    std::cerr << "foxglove_descriptor_dump: " << argv[1] << ": cannot write\n";
    return 1;
  }
  return 0;
}
