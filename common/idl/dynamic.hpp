#pragma once
// Run-time view of the IDL (the same files the generators read): parse the subset the
// project uses, then decode/encode CDR (XCDR1, with the encapsulation header) to and from
// JSON for any type by name. Used by `ece topic echo/pub`, the logger and the interop tests,
// so that tools need no per-type code and every type is covered the moment it is in idl/.
// No DDS headers: this is plain CDR.

#include "common/core/result.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ece::idl {

enum class Kind : std::uint8_t {
  kBool,
  kOctet,
  kChar,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat32,
  kFloat64,
  kString,
  kEnum,
  kStruct,
  kSequence,
  kArray
};

struct Type;

struct Member {
  std::string name;
  const Type* type = nullptr;
};

struct Type {
  Kind kind = Kind::kStruct;
  std::string name;                      // scoped name for structs/enums, keyword for primitives
  std::vector<Member> members;           // Struct
  std::vector<std::string> enumerators;  // Enum
  const Type* element = nullptr;         // Sequence, Array
  std::uint32_t bound = 0;               // Sequence/String bound (0: unbounded); Array length
};

class TypeRegistry {
 public:
  TypeRegistry();
  TypeRegistry(const TypeRegistry&) = delete;
  TypeRegistry& operator=(const TypeRegistry&) = delete;
  TypeRegistry(TypeRegistry&&) = default;

  // Parses every *.idl file in `dir` (following #include "x.idl" within it).
  static TypeRegistry fromDirectory(const std::string& dir);
  // Parses one file; #include lines are resolved against `include_dir`.
  void parseFile(const std::string& path, const std::string& include_dir);
  void parseText(const std::string& text, const std::string& filename, const std::string& include_dir = "");

  const Type* find(const std::string& scoped_name) const;  // e.g. "ece::msg::Belief"
  std::vector<std::string> structNames() const;
  // The IDL text of the file that defines a type (for self-describing logs).
  std::string sourceOf(const std::string& scoped_name) const;

 private:
  friend class Parser;
  Type* add(Type t);
  std::deque<Type> storage_;
  std::map<std::string, const Type*> named_;
  std::map<std::string, std::string> type_file_;  // scoped name -> file path
  std::set<std::string> parsed_files_;
};

// Decodes one sample (encapsulation header + CDR body). Throws Error naming the
// field path ("particles[2].q: sequence length 1000000 exceeds the 16 bytes left").
// Sequences longer than max_array become the string "<N elements>" when max_array > 0.
nlohmann::json decode(const Type& type, const std::uint8_t* data, std::size_t size, std::size_t max_array = 0);

// Checks that the bytes are a well-formed sample of `type` without building JSON.
// Returns "" or the reason. Cheap for large primitive sequences (bounds check only).
std::string validate(const Type& type, const std::uint8_t* data, std::size_t size);

// The bytes a well-formed sample of `type` occupies, encapsulation header included, or the
// reason it is not one (as validate()). Received samples can be longer: RTPS pads the
// payload to a multiple of 4, and neither vendor declares those bytes in the encapsulation
// options (a Cyclone writer leaves them uninitialized), so `size - sampleSize` (0-3) is that
// padding.
Result<std::size_t> sampleSize(const Type& type, const std::uint8_t* data, std::size_t size);

// What encode() does with a member the JSON leaves out.
enum class EncodeMode : std::uint8_t {
  kZeroMissing,  // absent members take their zero value (0, 0.0, false, "", first enumerator, [])
  kStrict,       // every member must be present: Error "request.client_id: missing ..."
};

// Encodes JSON to a sample (little-endian XCDR1, with header). Wrong JSON types and unknown
// members throw Error naming the field. An explicit null is a float's NaN (what decode()
// prints for NaN) and, outside strict mode, any other member's zero value.
std::vector<std::uint8_t> encode(const Type& type, const nlohmann::json& value,
                                 EncodeMode mode = EncodeMode::kZeroMissing);

// A random value of the type (for tests): sequences get up to max_sequence elements.
nlohmann::json randomValue(const Type& type, std::mt19937_64& rng, std::size_t max_sequence = 3);

}  // namespace ece::idl
