#include "commands/video_job.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <limits>
#include <string_view>

#include "commands/common.h"
#include "commands/progress.h"
#include "facies/anim/animation_export.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies::cli {

int RenderTimelineVideo(const Timeline& timeline, const Rig& rig, const KeyStates* states,
                        const RenderOptions& options, const VideoOptions& video,
                        const std::string& output, Renderer* renderer, bool progress) {
  const TimelineSampler sampler(timeline, rig);
  VideoWriter writer(output, options.width, options.height, video);
  const int frames = sampler.NumFrames(video.fps);
  std::unique_ptr<Progress> bar;
  if (progress) bar = std::make_unique<Progress>("render", frames);
  Mesh frame = rig.rest();
  RigParams params;
  for (int f = 0; f < frames; ++f) {
    PoseAt(rig, sampler, states, f / video.fps, &params, &frame.positions);
    writer.Write(renderer->Render(frame, options));
    if (bar) bar->Update(f + 1);
  }
  writer.Finish();
  return frames;
}

TemporaryWav::TemporaryWav(const Audio& audio) {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("facies-voice-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".wav");
  WriteWav(audio, path_);
}

TemporaryWav::~TemporaryWav() {
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

void ParseSize(const std::string& size, RenderOptions* options) {
  // Strictly WIDTHxHEIGHT in digits: sscanf's %d would wrap 4294967360 to 64.
  const size_t x = size.find('x');
  int64_t width = 0, height = 0;
  if (x == std::string::npos || !ParseWhole(std::string_view(size).substr(0, x), &width) ||
      !ParseWhole(std::string_view(size).substr(x + 1), &height)) {
    throw Error("--size: expected WIDTHxHEIGHT in pixels (e.g. 1280x720), got '" + Excerpt(size) +
                "'");
  }
  // Beyond int, beyond any frame: said with the number as written.
  constexpr int64_t kLargest = std::numeric_limits<int>::max();
  if (width > kLargest || height > kLargest) {
    throw Error(
        "--size: " +
        (width > kLargest ? "width " + std::to_string(width) : "height " + std::to_string(height)) +
        " is far beyond any frame facies renders");
  }
  // The size's own limits, apart from the other options' (their errors name them).
  RenderOptions size_only;
  size_only.width = static_cast<int>(width);
  size_only.height = static_cast<int>(height);
  try {
    size_only.Check();
  } catch (const Error& e) {
    throw Error(std::string("--size: ") + e.what());
  }
  options->width = size_only.width;
  options->height = size_only.height;
}

}  // namespace facies::cli
