// Rendering an animation into an MP4, frame by frame: shared by 'render' and 'say'.
#pragma once

#include <string>

#include "facies/anim/key_states.h"
#include "facies/anim/timeline.h"
#include "facies/render/renderer.h"
#include "facies/render/video_writer.h"
#include "facies/rig/rig.h"
#include "facies/speech/audio.h"

namespace facies::cli {

// Renders `timeline` on `rig` (with its key states, or null) into `output`; shows progress
// when `progress` is set. Returns the number of frames.
int RenderTimelineVideo(const Timeline& timeline, const Rig& rig, const KeyStates* states,
                        const RenderOptions& options, const VideoOptions& video,
                        const std::string& output, Renderer* renderer, bool progress);

// A sound written to a temporary WAV for ffmpeg to mux, removed when this goes.
class TemporaryWav {
 public:
  explicit TemporaryWav(const Audio& audio);
  ~TemporaryWav();
  TemporaryWav(const TemporaryWav&) = delete;
  TemporaryWav& operator=(const TemporaryWav&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// "--size WxH" into options.width/height, checked (names the option on error).
void ParseSize(const std::string& size, RenderOptions* options);

}  // namespace facies::cli
