// What ffprobe says of a media file, for the tests of what facies encodes.
#pragma once

#include <filesystem>
#include <string>

namespace facies::test {

// ffprobe's duration of the stream ("v:0", "a:0") in seconds; -1 without the stream or ffprobe.
double StreamDuration(const std::filesystem::path& path, const char* stream);

// A stand-in for ffmpeg, first on the PATH while it lives (FindFfmpeg finds it): a script in
// `folder` that reads `bytes` of its input, says `message` on stderr and dies, killed (SIGKILL)
// or with exit status 1. What the tests of an encoder failing mid-stream use.
class FakeFfmpeg {
 public:
  FakeFfmpeg(const std::filesystem::path& folder, long bytes, const std::string& message,
             bool killed);
  ~FakeFfmpeg();
  FakeFfmpeg(const FakeFfmpeg&) = delete;
  FakeFfmpeg& operator=(const FakeFfmpeg&) = delete;

 private:
  std::string saved_path_;
};

}  // namespace facies::test
