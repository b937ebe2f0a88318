#include "studio/project_dir.h"

#include <algorithm>
#include <system_error>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "studio/http_error.h"

namespace facies::studio {

namespace fs = std::filesystem;

ProjectDir::ProjectDir(const fs::path& root) {
  std::error_code error;
  fs::create_directories(root, error);
  if (error) throw Error(root.string() + ": cannot create the project folder: " + error.message());
  root_ = fs::canonical(root, error);
  if (error || !fs::is_directory(root_)) {
    throw Error(root.string() + ": the project is not a folder");
  }
}

bool ProjectDir::Inside(const fs::path& canonical) const {
  // Component by component, so that /p2 is not inside /p.
  auto [root_end, path_end] =
      std::mismatch(root_.begin(), root_.end(), canonical.begin(), canonical.end());
  return root_end == root_.end() && path_end != canonical.end();
}

fs::path ProjectDir::Resolve(std::string_view relative) const {
  const std::string shown = Excerpt(relative);
  if (relative.empty()) throw HttpError(403, "path: expected a file in the project, got nothing");
  if (relative.size() > 1000) throw HttpError(403, "path: longer than 1000 characters");
  if (relative.find('\0') != std::string_view::npos ||
      relative.find('\\') != std::string_view::npos) {
    throw HttpError(403, "path '" + shown + "': no NUL or backslash allowed");
  }
  const fs::path path(relative);
  if (path.is_absolute() || path.has_root_name() || relative.front() == '/') {
    throw HttpError(
        403, "path '" + shown + "': absolute paths are refused (name a file in the project)");
  }
  for (const fs::path& part : path) {
    if (part == "..") throw HttpError(403, "path '" + shown + "': '..' is refused");
  }
  // weakly_canonical follows every symbolic link in the part that exists, the file's own
  // included, so a link that points out of the project resolves outside and is refused.
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(root_ / path, error);
  if (error) throw HttpError(403, "path '" + shown + "': " + error.message());
  if (!Inside(resolved)) {
    throw HttpError(403, "path '" + shown + "': resolves outside the project");
  }
  return resolved;
}

fs::path ProjectDir::Existing(std::string_view relative) const {
  const fs::path path = Resolve(relative);
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw HttpError(404, "path '" + Excerpt(relative) + "': no such file in the project");
  }
  return path;
}

fs::path ProjectDir::Create(std::string_view relative, bool overwrite) const {
  const fs::path path = Resolve(relative);
  std::error_code error;
  if (fs::exists(fs::symlink_status(path, error))) {
    if (!overwrite) {
      throw HttpError(409, "path '" + Excerpt(relative) +
                               "': the file exists (ask to overwrite it to replace it)");
    }
    if (!fs::is_regular_file(path, error)) {
      throw HttpError(403, "path '" + Excerpt(relative) + "': not a regular file");
    }
  }
  fs::create_directories(path.parent_path(), error);
  if (error) throw Error("path '" + Excerpt(relative) + "': " + error.message());
  // The folders just made are real folders inside the project; check again in case one of
  // them raced into a link.
  if (!Inside(fs::weakly_canonical(path, error)) || error) {
    throw HttpError(403, "path '" + Excerpt(relative) + "': resolves outside the project");
  }
  return path;
}

std::string ProjectDir::Relative(const fs::path& inside) const {
  return inside.lexically_relative(root_).generic_string();
}

std::vector<std::string> ProjectDir::List() const {
  std::vector<std::string> files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(root_, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_regular_file(error) && !it->is_symlink(error)) files.push_back(Relative(it->path()));
    if (files.size() >= 10000) break;
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace facies::studio
