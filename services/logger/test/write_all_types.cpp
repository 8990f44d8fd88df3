// For the third-party check logger_foxglove_reads_omgidl: a Recorder file with five random
// samples of every struct of the IDL (topic "all/<type>"), and the values they hold as our
// codec reads them (ece::idl::decode), with enumerators as their numbers and 64-bit integers
// as decimal strings, which is how Foxglove's reader gives them back.
//
//   logger_write_all_types IDL_DIR OUT_DIR    prints the .mcap file's path; OUT_DIR/expected.json
#include "common/idl/dynamic.hpp"
#include "services/logger/recorder.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <random>

namespace {

nlohmann::json asFoxglove(const ece::idl::Type& t, const nlohmann::json& v) {
  using ece::idl::Kind;
  switch (t.kind) {
    case Kind::kStruct: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& m : t.members) out[m.name] = asFoxglove(*m.type, v.at(m.name));
      return out;
    }
    case Kind::kSequence:
    case Kind::kArray: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& e : v) out.push_back(asFoxglove(*t.element, e));
      return out;
    }
    case Kind::kEnum: {
      for (std::size_t i = 0; i < t.enumerators.size(); ++i) {
        if (t.enumerators[i] == v.get<std::string>()) return i;
      }
      throw ece::Error("enumerator " + v.dump() + " is not in " + t.name);
    }
    case Kind::kInt64: return std::to_string(v.get<std::int64_t>());
    case Kind::kUInt64: return std::to_string(v.get<std::uint64_t>());
    default: return v;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: logger_write_all_types IDL_DIR OUT_DIR\n";
    return 2;
  }
  try {
    auto schemas = ece::logger::IdlSchemas::fromDirectory(argv[1]);
    if (!schemas) throw ece::Error(schemas.error());
    const auto registry = ece::idl::TypeRegistry::fromDirectory(argv[1]);
    ece::logger::RecorderOptions o;
    o.output_dir = argv[2];
    o.prefix = "all_types";
    ece::logger::Recorder rec(o, std::make_shared<const ece::logger::IdlSchemas>(std::move(*schemas)));
    const std::int64_t t0 = 1'700'000'000'000'000'000;
    if (ece::Status s = rec.start(t0); !s) throw ece::Error(s.error());
    std::mt19937_64 rng(17);
    nlohmann::json expected = nlohmann::json::object();
    std::int64_t n = 0;
    for (const auto& name : registry.structNames()) {
      const auto* t = registry.find(name);
      const std::string topic = "all/" + name;
      for (int k = 0; k < 5; ++k) {
        const auto bytes = ece::idl::encode(*t, ece::idl::randomValue(*t, rng, 4));
        ece::Status s = rec.write({topic, name, bytes.data(), bytes.size(), t0 + n, t0 + n + 1});
        if (!s) throw ece::Error(s.error());
        ++n;
        expected[topic].push_back(asFoxglove(*t, ece::idl::decode(*t, bytes.data(), bytes.size())));
      }
    }
    if (ece::Status s = rec.close(); !s) throw ece::Error(s.error());
    std::ofstream(std::string(argv[2]) + "/expected.json") << expected.dump();
    std::cout << rec.currentPath() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "logger_write_all_types: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
