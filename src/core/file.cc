#include "facies/core/file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "facies/core/error.h"

namespace facies {
namespace fs = std::filesystem;
namespace {

// Built with append: GCC 12 warns falsely (-Wrestrict) on "'" + std::string.
std::string Quote(const fs::path& path) {
  std::string quoted(1, '\'');
  quoted.append(path.string()).push_back('\'');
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

std::string ReadFileToString(const fs::path& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(path.string() + ": no such file");
  if (fs::is_directory(status)) throw Error(path.string() + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open: " + ErrnoText());
  std::string bytes;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path.string() + ": cannot read");
  bytes.resize(static_cast<size_t>(size));
  in.seekg(0);
  in.read(bytes.data(), size);
  if (!in) throw Error(path.string() + ": cannot read");
  return bytes;
}

}  // namespace facies
