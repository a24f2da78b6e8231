// Whole-file reads for the file port (private): POSIX open/read, so no stdio
// buffer is allocated per frame, and a reused buffer keeps its capacity.
#pragma once

#include <didslam/status.hpp>

#include "text_fields.hpp"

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

/// The read* form of a memory parser: reads `path` whole and returns
/// parse(text, path, out, err). A null `out` is kInvalidArgument; *error may
/// be null (the message is then dropped).
template <typename Out, typename Parse>
Status readThenParse(const std::string& path, Out* out, std::string* error, Parse parse) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = fileError(path, "no output given");
    return Status::kInvalidArgument;
  }
  std::string text;
  const Status s = readTextFile(path, &text, err);
  if (s != Status::kOk) return s;
  return parse(text, path, out, err);
}

/// True when `path` names an existing regular file / folder.
bool isRegularFile(const std::string& path);
bool isDirectory(const std::string& path);

}  // namespace didslam::file::detail
