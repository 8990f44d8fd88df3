#include "common/core/file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace ece {
namespace {

namespace fs = std::filesystem;

// Why `path` cannot be read at all ("<path>: cannot read (...)"), empty when it may be.
std::string missingOrDirectory(const std::string& path, const fs::file_status& st, const std::error_code& ec) {
  if (ec || !fs::exists(st)) return path + ": cannot read (no such file)";
  if (fs::is_directory(st)) return path + ": cannot read (a directory, not a file)";
  return "";
}

}  // namespace

Result<std::string> readFile(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (std::string why = missingOrDirectory(path, st, ec); !why.empty()) return Result<std::string>::fail(why);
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

Result<std::uint64_t> regularFileSize(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (std::string why = missingOrDirectory(path, st, ec); !why.empty()) return Result<std::uint64_t>::fail(why);
  if (!fs::is_regular_file(st)) return Result<std::uint64_t>::fail(path + ": cannot read (not a regular file)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return Result<std::uint64_t>::fail(path + ": cannot read (" + ec.message() + ")");
  return Result<std::uint64_t>::ok(size);
}

std::string realDirectoryOf(const std::string& path) {
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::path(path), ec);
  return (ec ? fs::path(path) : real).parent_path().string();
}

}  // namespace ece
