#include "facies/core/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

#include "facies/core/error.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

// A path as messages show it: cut to a sane length (a path may be 4 KiB).
std::string Shown(const fs::path& path) { return Excerpt(path.string(), 240); }

// Built with append: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
std::string Quote(const fs::path& path) {
  std::string quoted(1, '\'');
  quoted.append(Shown(path)).push_back('\'');
  return quoted;
}

std::string ErrnoText() { return std::strerror(errno); }

// Opens a new, unique file beside `path` (O_EXCL, so never an existing one).
int CreateTemporaryBeside(const fs::path& path, fs::path* temporary) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name(1, '.');
    name.append(path.filename().string()).append(".tmp");
    name.append(std::to_string(::getpid())).append("_").append(std::to_string(counter++));
    *temporary = path.parent_path() / name;
    const int fd = ::open(temporary->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  return -1;
}

}  // namespace

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  if (path.empty()) throw Error("cannot write a file with an empty name");
  if (fs::is_directory(path, ec)) {
    throw Error("cannot write " + Quote(path) + ": it is a directory, expected a file name");
  }
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) {
    throw Error("cannot write " + Quote(path) + ": the folder " + Quote(folder) +
                " does not exist");
  }
  fs::path temporary;
  const int fd = CreateTemporaryBeside(folder / path.filename(), &temporary);
  if (fd < 0) throw Error("cannot write " + Quote(path) + ": " + ErrnoText());
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = ErrnoText();
      ::close(fd);
      ::unlink(temporary.c_str());
      throw Error("cannot write " + Quote(path) + ": " + reason);
    }
    written += static_cast<size_t>(n);
  }
  if (::close(fd) != 0 || ::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = ErrnoText();
    ::unlink(temporary.c_str());
    throw Error("cannot write " + Quote(path) + ": " + reason);
  }
}

uint64_t CheckInputFile(const fs::path& path, uint64_t max_bytes) {
  if (path.empty()) throw Error("an input file name is empty");
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw Error(Shown(path) + ": no such file");
    throw Error(Shown(path) + ": cannot read: " + ErrnoText());
  }
  const char* kind = nullptr;
  if (S_ISDIR(info.st_mode)) kind = "a directory";
  if (S_ISFIFO(info.st_mode)) kind = "a FIFO (named pipe)";
  if (S_ISSOCK(info.st_mode)) kind = "a socket";
  if (S_ISCHR(info.st_mode)) kind = "a character device";
  if (S_ISBLK(info.st_mode)) kind = "a block device";
  if (kind != nullptr || !S_ISREG(info.st_mode)) {
    throw Error(Shown(path) + ": is " + (kind ? kind : "not a regular file") +
                ", expected a regular file");
  }
  const auto size = static_cast<uint64_t>(info.st_size);
  if (size > max_bytes) {
    throw Error(Shown(path) + ": is " + std::to_string(size) + " bytes, more than the " +
                std::to_string(max_bytes) + " facies reads");
  }
  return size;
}

std::string ReadFileToString(const fs::path& path, uint64_t max_bytes) {
  CheckInputFile(path, max_bytes);
  // O_NONBLOCK: a FIFO swapped in after the check must not block the open; fstat then checks
  // what was opened.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw Error(Shown(path) + ": cannot open: " + ErrnoText());
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) ||
      static_cast<uint64_t>(info.st_size) > max_bytes) {
    ::close(fd);
    throw Error(Shown(path) + ": changed while it was read, expected a regular file");
  }
  std::string bytes(static_cast<size_t>(info.st_size), '\0');
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = ErrnoText();
      ::close(fd);
      throw Error(Shown(path) + ": cannot read: " + reason);
    }
    if (n == 0) break;  // shrank while read: take what is there
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
  return bytes;
}

}  // namespace facies
