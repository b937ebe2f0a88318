#include "facies/render/animation_video.h"

#include <cstdio>

#include "facies/core/error.h"
#include "facies/render/video_writer.h"

namespace facies {

int RenderAnimationVideo(const Animation& animation, const Rig& rig, const RenderOptions& options,
                         double fps, const std::filesystem::path& path, Renderer* renderer,
                         const std::function<void(int, int)>& progress) {
  VideoOptions video;
  video.fps = fps;
  video.audio = animation.sound_file;
  if (animation.sound_file.empty()) video.sound = animation.sound;
  VideoWriter writer(path, options.width, options.height, video);
  Mesh frame = rig.rest();
  const int frames =
      ForEachPosedFrame(animation, rig, fps, progress, [&](int, const Positions& positions) {
        frame.positions = positions;
        writer.Write(renderer->Render(frame, options));
      });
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
    if (renderer == nullptr)
      throw Error(path.string() +
                  ": this table lists videos but was given no renderer to draw them");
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
