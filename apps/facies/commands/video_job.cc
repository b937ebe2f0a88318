#include "commands/video_job.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>

#include "commands/progress.h"
#include "facies/anim/animation_export.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"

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
  if (std::sscanf(size.c_str(), "%dx%d", &options->width, &options->height) != 2)
    throw Error("--size: expected WIDTHxHEIGHT, got '" + size + "'");
  try {
    options->Check();
  } catch (const Error& e) {
    throw Error(std::string("--size: ") + e.what());
  }
}

}  // namespace facies::cli
