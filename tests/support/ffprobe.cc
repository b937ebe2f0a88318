#include "support/ffprobe.h"

#include <cstdio>
#include <string>

namespace facies::test {

double StreamDuration(const std::filesystem::path& path, const char* stream) {
  const std::string command = std::string("ffprobe -v error -select_streams ") + stream +
                              " -show_entries stream=duration -of csv=p=0 '" + path.string() + "'";
  FILE* pipe = popen(command.c_str(), "r");
  double duration = -1.0;
  if (pipe != nullptr) {
    if (std::fscanf(pipe, "%lf", &duration) != 1) duration = -1.0;
    pclose(pipe);
  }
  return duration;
}

}  // namespace facies::test
