#include "facies/mocap/marker_io.h"

#include <algorithm>
#include <cctype>

#include "facies/core/error.h"
#include "facies/core/file.h"

namespace facies {

namespace {

enum class Format { kC3d, kTrc, kCsv };

Format FormatOf(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".c3d") return Format::kC3d;
  if (ext == ".trc") return Format::kTrc;
  if (ext == ".csv") return Format::kCsv;
  throw Error(path.string() + ": unknown marker take extension '" + ext +
              "', expected .c3d, .trc or .csv");
}

}  // namespace

MarkerTake ReadMarkerTake(const std::filesystem::path& path) {
  const Format format = FormatOf(path);
  const std::string bytes = ReadFileToString(path);
  const std::string source = path.string();
  switch (format) {
    case Format::kC3d:
      return MarkerTakeFromC3d(bytes, source);
    case Format::kTrc:
      return MarkerTakeFromTrc(bytes, source);
    case Format::kCsv:
      break;
  }
  return MarkerTakeFromCsv(bytes, source);
}

void WriteMarkerTake(const MarkerTake& take, const std::filesystem::path& path) {
  const Format format = FormatOf(path);
  take.Validate(path.string());
  std::string bytes;
  try {
    switch (format) {
      case Format::kC3d:
        bytes = MarkerTakeToC3d(take);
        break;
      case Format::kTrc: {
        // The first line names the file itself.
        const std::string placeholder = "\ttake.trc\n";
        bytes = MarkerTakeToTrc(take);
        const std::string name = path.filename().string();
        if (name.find_first_of("\t\r\n") == std::string::npos) {
          bytes.replace(bytes.find(placeholder), placeholder.size(), "\t" + name + "\n");
        }
        break;
      }
      case Format::kCsv:
        bytes = MarkerTakeToCsv(take);
        break;
    }
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
  WriteFileAtomically(path, bytes);
}

}  // namespace facies
