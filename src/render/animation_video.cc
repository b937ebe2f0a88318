#include "facies/render/animation_video.h"

#include <cstdio>

#include "facies/core/error.h"
#include "facies/render/video_writer.h"

namespace facies {

int RenderAnimationVideo(const Animation& animation, const Rig& rig, const RenderOptions& options,
                         double fps, const std::filesystem::path& path, Renderer* renderer,
                         const std::function<void(int, int)>& progress,
                         const VideoOptions& video_options) {
  VideoOptions video = video_options;
  video.fps = fps;
  video.audio = animation.sound_file;
  video.sound = animation.sound_file.empty() ? animation.sound : Audio{};
  VideoWriter writer(path, options.width, options.height, video);
  Mesh frame = rig.rest();
  // Write takes the rendered image and returns once it is queued: the next frame is posed and
  // rendered while the writer thread feeds this one to ffmpeg.
  const int frames =
      ForEachPosedFrame(animation, rig, fps, progress, [&](int, const Positions& positions) {
        frame.positions = positions;
        writer.Write(renderer->Render(frame, options));
      });
  writer.Finish();
  return frames;
}

void AddVideoFormat(AnimationFormats* formats, const RenderOptions& options, Renderer* renderer,
                    const VideoOptions& video_options) {
  AnimationFormat video;
  video.names = {"mp4"};
  video.extensions = {".mp4"};
  video.motion = "the rendered face (H.264), as seen";
  video.key_states = true;
  video.sound = true;
  video.write = [options, renderer, video_options](const Animation& animation, const Rig& rig,
                                                   const std::filesystem::path& path,
                                                   const AnimationWriteOptions& write) {
    if (renderer == nullptr)
      throw Error(path.string() +
                  ": this table lists videos but was given no renderer to draw them");
    const double fps = write.fps > 0 ? write.fps : animation.timeline.fps;
    const int frames = RenderAnimationVideo(animation, rig, options, fps, path, renderer,
                                            write.progress, video_options);
    const bool sound = !animation.sound_file.empty() || !animation.sound.empty();
    char text[160];
    std::snprintf(text, sizeof text, "%d frames, %dx%d at %g fps%s; ", frames, options.width,
                  options.height, fps, sound ? ", with sound" : "");
    return text + renderer->Description();
  };
  formats->Add(std::move(video));
}

}  // namespace facies
