#pragma once
// Whole-file reads with an error that names the file.
#include "common/core/result.hpp"

#include <cstddef>
#include <string>

namespace ece {

// The file's bytes. Fails with "<path>: cannot read (...)" when it is missing, a directory
// or unreadable, and with "<path>: N bytes exceed the limit of M" when larger than
// max_bytes, before reading it.
Result<std::string> readFile(const std::string& path, std::size_t max_bytes = std::size_t(1) << 30);

// The folder of the file at `path`, symlinks resolved: relative paths inside a file are
// relative to it (an installed config links to the source tree's, whose neighbours it names).
std::string realDirectoryOf(const std::string& path);

}  // namespace ece
