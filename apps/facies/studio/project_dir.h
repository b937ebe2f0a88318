// The studio's project folder: every path a request names is resolved inside it, or refused.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facies::studio {

class ProjectDir {
 public:
  // Creates the folder when it does not exist; keeps its canonical path.
  explicit ProjectDir(const std::filesystem::path& root);
  const std::filesystem::path& root() const { return root_; }

  // The file a request names, relative to the project, as a canonical path inside it. Refused
  // (HttpError 403): an empty or absolute path, a backslash, a NUL, a '..' component (the URL is
  // decoded before this, so "%2e%2e" is one too), or a path whose canonical form (symbolic
  // links followed, in the folders that exist) leaves the project. The file itself may be
  // missing (a save); its folder is created only by Create().
  std::filesystem::path Resolve(std::string_view relative) const;
  // Resolve(), and the file must exist as a regular file (HttpError 404 otherwise).
  std::filesystem::path Existing(std::string_view relative) const;
  // Resolve() for a new file: its folders are created inside the project; HttpError 409 when
  // the file exists and `overwrite` is false. Writers then write it atomically (temporary file
  // and rename, core/file.h), so a failed write leaves the old file.
  std::filesystem::path Create(std::string_view relative, bool overwrite) const;
  // The path relative to the project, with '/' separators (for replies).
  std::string Relative(const std::filesystem::path& inside) const;
  // Regular files under the project, relative, sorted; symbolic links are not followed.
  std::vector<std::string> List() const;

 private:
  bool Inside(const std::filesystem::path& canonical) const;
  std::filesystem::path root_;
};

}  // namespace facies::studio
