#pragma once
// Whole-file reads with an error that names the file.
#include "common/core/result.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace ece {

// The file's bytes. Fails with "<path>: cannot read (...)" when it is missing, a directory
// or unreadable, and with "<path>: N bytes exceed the limit of M" when larger than
// max_bytes, before reading it.
Result<std::string> readFile(const std::string& path, std::size_t max_bytes = std::size_t(1) << 30);

// The size of the regular file at `path`, for readers that check a file before reading it
// in parts. Fails with readFile's "<path>: cannot read (...)" when it is missing or a
// directory, and also when it is something else (a FIFO, a device), whose size means nothing.
Result<std::uint64_t> regularFileSize(const std::string& path);

// The folder of the file at `path`, symlinks resolved: relative paths inside a file are
// relative to it (an installed config links to the source tree's, whose neighbours it names).
std::string realDirectoryOf(const std::string& path);

}  // namespace ece
