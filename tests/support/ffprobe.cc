#include "support/ffprobe.h"

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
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

FakeFfmpeg::FakeFfmpeg(const std::filesystem::path& folder, long bytes, const std::string& message,
                       bool killed) {
  const std::filesystem::path script = folder / "ffmpeg";
  std::ofstream(script) << "#!/bin/sh\nhead -c " << bytes << " > /dev/null\necho '" << message
                        << "' >&2\n"
                        << (killed ? "kill -KILL $$\n" : "exit 1\n");
  ::chmod(script.c_str(), 0755);
  const char* path = std::getenv("PATH");
  saved_path_ = path ? path : "/usr/bin:/bin";
  ::setenv("PATH", (folder.string() + ":" + saved_path_).c_str(), 1);
}

FakeFfmpeg::~FakeFfmpeg() { ::setenv("PATH", saved_path_.c_str(), 1); }

}  // namespace facies::test
