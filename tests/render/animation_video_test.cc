#include "facies/render/animation_video.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "facies/render/video_writer.h"
#include "support/default_rig.h"
#include "support/ffprobe.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::FakeFfmpeg;
using test::StreamDuration;
using ::testing::HasSubstr;

// The jaw opening from shut to wide over `duration` seconds.
Animation JawOpening(double duration, double fps) {
  Animation animation;
  animation.timeline.duration = duration;
  animation.timeline.fps = fps;
  animation.timeline.layers.push_back(
      {"keys",
       LayerMode::kAdditive,
       1.0f,
       {},
       {{"jaw_open", {MakeKey(0.0, 0.0f), MakeKey(duration, 1.0f)}}},
       {}});
  return animation;
}

TEST(AnimationVideoTest, TheMp4FormatRendersTheMotionWithItsSoundInMemory) {
  ASSERT_FALSE(FindFfmpeg().empty()) << "ffmpeg is needed (scripts/deps installs it)";
  Animation animation = JawOpening(0.5, 10.0);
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

TEST(AnimationVideoTest, AnEncoderDyingMidStreamLeavesNothing) {
  Animation animation = JawOpening(4.0, 30.0);
  RenderOptions options;
  options.width = 64;
  options.height = 64;
  Renderer renderer;
  test::TempDir bin, dir;
  const FakeFfmpeg fake(bin.path(), 100000, "x264 [error]: malloc failed", true);
  int last = 0;
  const std::string error = test::ErrorOf([&] {
    RenderAnimationVideo(animation, test::DefaultRig(), options, 30.0, dir / "jaw.mp4", &renderer,
                         [&](int done, int) { last = done; });
  });
  EXPECT_THAT(error, HasSubstr("ffmpeg could not write"));
  EXPECT_THAT(error, HasSubstr("x264 [error]: malloc failed"));
  EXPECT_LT(last, 121) << "stopped at the failure, not after rendering every frame";
  EXPECT_EQ(dir.CountEntries(), 0);
}

}  // namespace
}  // namespace facies
