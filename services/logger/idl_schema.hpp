#pragma once
// OMG IDL schemas for MCAP (schema encoding "omgidl", as Foxglove and the `mcap` CLI read
// them): for a type of the project's IDL (idl/*.idl, read at run time), one self-contained
// IDL text that defines the type and everything it uses.
//
// The text is built from the IDL files themselves, so comments, units and annotations
// (@final: XCDR1) travel with the log: the file that defines the type and every file it
// includes, transitively, each once, dependencies first; every preprocessor line (#include,
// and the include guards #ifndef/#define/#endif, which are pointless without includes) is
// removed, and each file starts with a "// ---- <file name> ----" comment. The whole file
// is copied, not only the types needed, so a schema may define more types than its own (a
// file's comments and its neighbours stay together); what it must not do is depend on
// anything outside itself, which fromDirectory() checks by parsing every schema text alone
// with ece::idl::TypeRegistry::parseText.
#include "common/core/result.hpp"
#include "common/idl/dynamic.hpp"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ece::logger {

class IdlSchemas {
 public:
  // Reads every *.idl file of `dir` (the run-time IDL: ece::dataPath("idl")). Fails naming
  // the file when one does not parse or includes a file that is not there.
  static Result<IdlSchemas> fromDirectory(const std::string& dir);

  // The schema text of a fully scoped type name as the topic registry spells it
  // ("ece::msg::EceGraph"), or nullopt when no IDL file defines it (or its text does not
  // parse alone: then why() says so).
  std::optional<std::string> schemaText(const std::string& type) const;
  // Why schemaText(type) has none, for the channel's metadata.
  std::string why(const std::string& type) const;
  // The IDL files (names relative to the directory) the type's schema is made of, in order.
  std::vector<std::string> filesOf(const std::string& type) const;
  // The parsed type (of every file of the directory together), or null.
  const idl::Type* type(const std::string& name) const;

 private:
  struct File {
    std::string text;
    std::vector<std::string> includes;  // as written: "Common.idl"
  };
  std::string dir_;
  std::shared_ptr<const idl::TypeRegistry> registry_;
  std::map<std::string, File> files_;                 // file name -> text and includes
  std::map<std::string, std::string> defining_file_;  // type -> file name
  std::map<std::string, std::string> schemas_;        // type -> text (parsed alone: OK)
  std::map<std::string, std::string> problems_;       // type -> why it has no schema
};

// The schema text for a list of files (names of `files`, in order): exposed for tests.
std::string concatenateIdl(const std::vector<std::pair<std::string, std::string>>& name_and_text);

}  // namespace ece::logger
