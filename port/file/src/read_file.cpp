// Whole-file reads with POSIX calls (EINTR retried).
#include "read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "text_fields.hpp"

namespace didslam::file::detail {
namespace {

Status openError(const std::string& path, int err, std::string* error) {
  const bool missing = err == ENOENT || err == ENOTDIR;
  *error = fileError(path, std::string(missing ? "no such file" : "cannot open") + " (" + std::strerror(err) + ")");
  return missing ? Status::kNotFound : Status::kBadData;
}

// Reads the whole file into `out` (a std::vector<uint8_t> or std::string).
template <typename Buffer>
Status readAll(const std::string& path, Buffer* out, std::string* error) {
  int fd = -1;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) return openError(path, errno, error);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return openError(path, err, error);
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    *error = fileError(path, "is a folder, not a file");
    return Status::kBadData;
  }
  // A regular file's size is known; pipes and devices are read in chunks
  // up to the cap.
  std::size_t size = 0;
  std::size_t want = S_ISREG(st.st_mode) ? std::size_t(st.st_size) : std::size_t(1) << 16;
  if (S_ISREG(st.st_mode) && std::uint64_t(st.st_size) > kMaxFileBytes) {
    ::close(fd);
    *error = fileError(path, "larger than 1 GiB");
    return Status::kBadData;
  }
  out->resize(want);
  while (true) {
    if (size == out->size()) {
      // Everything fstat promised is in: one probe byte tells the end of the
      // file from a file that grew since (or a stream), without growing the
      // buffer in the common case.
      char probe = 0;
      ssize_t p = 0;
      do {
        p = ::read(fd, &probe, 1);
      } while (p < 0 && errno == EINTR);
      if (p == 0) break;
      if (p < 0) {
        const int err = errno;
        ::close(fd);
        *error = fileError(path, std::string("read failed (") + std::strerror(err) + ")");
        return Status::kBadData;
      }
      if (out->size() >= kMaxFileBytes) {
        ::close(fd);
        *error = fileError(path, "larger than 1 GiB");
        return Status::kBadData;
      }
      out->resize(out->size() + (std::size_t(1) << 16));
      (*out)[size++] = static_cast<typename Buffer::value_type>(probe);
    }
    const ssize_t n = ::read(fd, &(*out)[size], out->size() - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      *error = fileError(path, std::string("read failed (") + std::strerror(err) + ")");
      return Status::kBadData;
    }
    if (n == 0) break;
    size += std::size_t(n);
  }
  ::close(fd);
  out->resize(size);
  return Status::kOk;
}

}  // namespace

Status readFileBytes(const std::string& path, std::vector<std::uint8_t>* bytes, std::string* error) {
  return readAll(path, bytes, error);
}

Status readTextFile(const std::string& path, std::string* text, std::string* error) {
  return readAll(path, text, error);
}

bool isRegularFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool isDirectory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace didslam::file::detail
