#include "facies/render/animation_video.h"

#include <cstdio>

#include "facies/anim/animation_export.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/render/video_writer.h"

namespace facies {

int RenderAnimationVideo(const Animation& animation, const Rig& rig, const RenderOptions& options,
                         double fps, const std::filesystem::path& path, Renderer* renderer,
                         const std::function<void(int, int)>& progress) {
  VideoOptions video;
  video.fps = fps;
  video.audio = animation.sound_file;
  if (animation.sound_file.empty()) video.sound = animation.sound;
  const TimelineSampler sampler(animation.timeline, rig);
  VideoWriter writer(path, options.width, options.height, video);
  const int frames = sampler.NumFrames(fps);
  const KeyStates* states = animation.states.empty() ? nullptr : &animation.states;
  Mesh frame = rig.rest();
  RigParams params;
  if (progress) progress(0, frames);
  for (int f = 0; f < frames; ++f) {
    PoseAt(rig, sampler, states, f / fps, &params, &frame.positions);
    writer.Write(renderer->Render(frame, options));
    if (progress) progress(f + 1, frames);
  }
  writer.Finish();
  return frames;
}

void AddVideoFormat(AnimationFormats* formats, const RenderOptions& options, Renderer* renderer) {
  AnimationFormat video;
  video.names = {"mp4"};
  video.extensions = {".mp4"};
  video.motion = "the rendered face (H.264), as seen";
  video.key_states = true;
  video.sound = true;
  video.write = [options, renderer](const Animation& animation, const Rig& rig,
                                    const std::filesystem::path& path,
                                    const AnimationWriteOptions& write) {
    const double fps = write.fps > 0 ? write.fps : animation.timeline.fps;
    const int frames =
        RenderAnimationVideo(animation, rig, options, fps, path, renderer, write.progress);
    const bool sound = !animation.sound_file.empty() || !animation.sound.empty();
    char text[160];
    std::snprintf(text, sizeof text, "%d frames, %dx%d at %g fps%s; ", frames, options.width,
                  options.height, fps, sound ? ", with sound" : "");
    return text + renderer->Description();
  };
  formats->Add(std::move(video));
}

}  // namespace facies
