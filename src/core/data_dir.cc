#include "facies/core/data_dir.h"

#include <cstdlib>

#include "facies/core/error.h"

namespace facies {
namespace fs = std::filesystem;

std::filesystem::path DataDir() {
  constexpr const char* kMarker = "head.glb";
  std::error_code ec;
  if (const char* env = std::getenv("FACIES_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!fs::exists(fs::path(env) / kMarker, ec)) {
      throw Error(std::string("FACIES_DATA_DIR=") + env + ": no " + kMarker +
                  " there (expected facies' data folder)");
    }
    return env;
  }
  for (const char* dir : {FACIES_SOURCE_DATA_DIR, FACIES_INSTALL_DATA_DIR}) {
    if (fs::exists(fs::path(dir) / kMarker, ec)) return dir;
  }
  throw Error(std::string("facies' data folder was not found (looked in ") +
              FACIES_SOURCE_DATA_DIR + " and " + FACIES_INSTALL_DATA_DIR +
              "); set FACIES_DATA_DIR");
}

}  // namespace facies
