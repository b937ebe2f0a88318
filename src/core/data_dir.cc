#include "facies/core/data_dir.h"

#include <cstdlib>
#include <string>

#include "facies/core/error.h"

namespace facies {
namespace fs = std::filesystem;

namespace {

// The data installed beside the running program: <its folder>/FACIES_DATA_DIR_FROM_BIN
// (../share/facies), so that an installed facies finds its own data wherever its prefix was
// moved (a Debian package under /usr, `dpkg -x` into a folder, `cmake --install --prefix`).
// Empty where /proc/self/exe cannot be read.
fs::path DataBesideProgram() {
  std::error_code ec;
  const fs::path program = fs::read_symlink("/proc/self/exe", ec);
  if (ec || program.empty()) return {};
  return (program.parent_path() / FACIES_DATA_DIR_FROM_BIN).lexically_normal();
}

}  // namespace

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
  const fs::path beside = DataBesideProgram();
  if (!beside.empty() && fs::exists(beside / kMarker, ec)) return beside;
  for (const char* dir : {FACIES_SOURCE_DATA_DIR, FACIES_INSTALL_DATA_DIR}) {
    if (fs::exists(fs::path(dir) / kMarker, ec)) return dir;
  }
  throw Error(std::string("facies' data folder was not found (looked in ") +
              (beside.empty() ? std::string() : beside.string() + ", ") + FACIES_SOURCE_DATA_DIR +
              " and " + FACIES_INSTALL_DATA_DIR + "); set FACIES_DATA_DIR");
}

}  // namespace facies
