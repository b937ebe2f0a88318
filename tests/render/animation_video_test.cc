#include "facies/render/animation_video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "facies/render/video_writer.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

// ffprobe's duration of the video or audio stream, in seconds; -1 without the stream.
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

TEST(AnimationVideoTest, TheMp4FormatRendersTheMotionWithItsSoundInMemory) {
  ASSERT_FALSE(FindFfmpeg().empty()) << "ffmpeg is needed (scripts/deps installs it)";
  Animation animation;
  animation.timeline.duration = 0.5;
  animation.timeline.fps = 10.0;
  animation.timeline.layers.push_back({"keys",
                                       LayerMode::kAdditive,
                                       1.0f,
                                       {},
                                       {{"jaw_open", {MakeKey(0.0, 0.0f), MakeKey(0.5, 1.0f)}}},
                                       {}});
  animation.sound.sample_rate = 8000;
  for (int i = 0; i < 4000; ++i) animation.sound.samples.push_back(0.3f * std::sin(0.05f * i));
  RenderOptions options;
  options.width = 64;
  options.height = 64;
  Renderer renderer;
  AnimationFormats formats = AnimationFormats::Builtin();
  AddVideoFormat(&formats, options, &renderer);
  test::TempDir dir;
  const AnimationWriteSummary summary =
      WriteAnimation(animation, test::DefaultRig(), dir / "jaw.mp4", {}, formats);
  EXPECT_THAT(summary.description, HasSubstr("6 frames, 64x64 at 10 fps, with sound"));
  EXPECT_NEAR(StreamDuration(dir / "jaw.mp4", "v:0"), 0.6, 0.11);  // 6 frames at 10 fps
  EXPECT_NEAR(StreamDuration(dir / "jaw.mp4", "a:0"), 0.6, 0.15);  // padded to the picture
  EXPECT_EQ(dir.CountEntries(), 1);  // the video; no temporary sound, no WAV beside
}

}  // namespace
}  // namespace facies
