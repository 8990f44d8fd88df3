#include "common/core/file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace ece {

Result<std::string> readFile(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return Result<std::string>::fail(path + ": cannot read (no such file)");
  if (fs::is_directory(st)) return Result<std::string>::fail(path + ": cannot read (a directory, not a file)");
  if (fs::is_regular_file(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > max_bytes) {
      return Result<std::string>::fail(path + ": " + std::to_string(size) + " bytes exceed the limit of " +
                                       std::to_string(max_bytes));
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<std::string>::fail(path + ": cannot read (" + std::strerror(errno) + ")");
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      return Result<std::string>::fail(path + ": more than " + std::to_string(max_bytes) + " bytes");
    }
  }
  if (in.bad()) return Result<std::string>::fail(path + ": read error");
  return Result<std::string>::ok(std::move(text));
}

std::string realDirectoryOf(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::path(path), ec);
  return (ec ? fs::path(path) : real).parent_path().string();
}

}  // namespace ece
