#include "common/core/paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace ece {

std::string dataDir() {
  if (const char* env = std::getenv("ECE_DATA_DIR"); env && *env) return env;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/ece";  // no /proc: relative to the working directory
  return (exe.parent_path().parent_path() / "share" / "ece").string();
}

std::string dataPath(const std::string& relative) { return dataDir() + "/" + relative; }

}  // namespace ece
