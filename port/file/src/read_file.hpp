// Whole-file reads for the file port (private): POSIX open/read, so no stdio
// buffer is allocated per frame, and a reused buffer keeps its capacity.
#pragma once

#include <didslam/status.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace didslam::file::detail {

/// Largest file the port reads (a frame or an index): 1 GiB.
constexpr std::size_t kMaxFileBytes = std::size_t(1) << 30;

/// Reads all of `path` into *bytes (resized to the file's size; its capacity
/// is kept, so reading same-sized files again allocates nothing).
/// kNotFound: no such file or folder; kBadData: cannot be opened or read (a
/// folder, no permission, an I/O error) or larger than kMaxFileBytes. *error
/// is "path: reason".
Status readFileBytes(const std::string& path, std::vector<std::uint8_t>* bytes, std::string* error);
/// The same for a text file.
Status readTextFile(const std::string& path, std::string* text, std::string* error);

/// True when `path` names an existing regular file / folder.
bool isRegularFile(const std::string& path);
bool isDirectory(const std::string& path);

}  // namespace didslam::file::detail
