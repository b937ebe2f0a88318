#include "facies/render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "facies/render/contact_sheet.h"
#include "support/ffprobe.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::FakeFfmpeg;
using test::StreamDuration;
using ::testing::HasSubstr;

// A mono 16-bit WAV of a sine tone.
void WriteWav(const std::filesystem::path& path, double seconds, int rate = 22050) {
  const uint32_t samples = static_cast<uint32_t>(seconds * rate);
  std::string out = "RIFF";
  auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  auto u16 = [&out](uint16_t v) { out.append(reinterpret_cast<const char*>(&v), 2); };
  u32(36 + 2 * samples);
  out += "WAVEfmt ";
  u32(16), u16(1), u16(1), u32(static_cast<uint32_t>(rate)), u32(static_cast<uint32_t>(2 * rate)),
      u16(2), u16(16);
  out += "data";
  u32(2 * samples);
  for (uint32_t i = 0; i < samples; ++i)
    u16(static_cast<uint16_t>(static_cast<int16_t>(8000 * std::sin(0.05 * i))));
  test::WriteText(path, out);
}

Image Frame(int width, int height, uint8_t shade) {
  return Image{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 3, shade)};
}

TEST(VideoWriterTest, WritesH264WithSoundThatEndsWithThePicture) {
  ASSERT_FALSE(FindFfmpeg().empty()) << "ffmpeg is needed (scripts/deps installs it)";
  test::TempDir dir;
  WriteWav(dir / "voice.wav", 1.5);
  VideoOptions options;
  options.fps = 10.0;
  options.audio = dir / "voice.wav";
  {
    VideoWriter writer(dir / "out.mp4", 65, 48, options);  // odd width: padded to even
    for (int f = 0; f < 20; ++f) writer.Write(Frame(65, 48, static_cast<uint8_t>(10 * f)));
    writer.Finish();
    EXPECT_EQ(writer.frames(), 20);
  }
  const double video = StreamDuration(dir / "out.mp4", "v:0"),
               audio = StreamDuration(dir / "out.mp4", "a:0");
  EXPECT_NEAR(video, 2.0, 0.11);
  EXPECT_NEAR(audio, video, 0.1 + 0.03)
      << "sound and picture end within a frame";  // + an AAC frame
  EXPECT_EQ(dir.CountEntries(), 2);               // voice.wav and out.mp4: nothing temporary left
}

TEST(VideoWriterTest, FailuresLeaveNoFile) {
  test::TempDir dir;
  EXPECT_THAT(test::ErrorOf([&] { VideoWriter(dir / "no/x.mp4", 64, 64, {}); }),
              HasSubstr("does not exist"));
  VideoOptions options;
  options.audio = dir / "missing.wav";
  EXPECT_THAT(test::ErrorOf([&] { VideoWriter(dir / "x.mp4", 64, 64, options); }),
              HasSubstr("missing.wav: no such audio file"));
  {
    VideoWriter abandoned(dir / "y.mp4", 64, 64, {});
    abandoned.Write(Frame(64, 64, 0));
    EXPECT_THAT(test::ErrorOf([&] { abandoned.Write(Frame(32, 32, 0)); }),
                HasSubstr("frame 1 is 32x32, the video is 64x64"));
  }  // destroyed without Finish()
  EXPECT_EQ(dir.CountEntries(), 0);
  options = {};
  options.fps = 0.5;
  EXPECT_THAT(test::ErrorOf([&] { options.Check(); }), HasSubstr("fps 0.500000 is outside 1..240"));
}

TEST(VideoWriterTest, FfmpegDyingMidStreamIsAnErrorAndLeavesNoFile) {
  for (const int queue : {3, 0}) {  // on the writer thread and on the caller's
    for (const bool killed : {true, false}) {
      SCOPED_TRACE("queue " + std::to_string(queue) + (killed ? ", killed" : ", exit 1"));
      test::TempDir bin, dir;
      const FakeFfmpeg fake(bin.path(), 200000, "encoder: out of memory", killed);
      VideoOptions options;
      options.queue = queue;
      VideoWriter writer(dir / "out.mp4", 64, 64, options);
      // 64x64 RGB is 12 KB a frame: the pipe's buffer fills soon after ffmpeg is gone.
      const std::string error = test::ErrorOf([&] {
        for (int f = 0; f < 2000; ++f) writer.Write(Frame(64, 64, static_cast<uint8_t>(f)));
        writer.Finish();
      });
      EXPECT_THAT(error, HasSubstr("ffmpeg could not write " + (dir / "out.mp4").string()));
      EXPECT_THAT(error, HasSubstr("encoder: out of memory"));
      EXPECT_LT(writer.frames(), 2000) << "the failure is seen while writing, not at the end";
      EXPECT_FALSE(std::filesystem::exists(dir / "out.mp4"));
      EXPECT_EQ(dir.CountEntries(), 0) << "no temporary file, log or sound left";
      EXPECT_THAT(test::ErrorOf([&] { writer.Write(Frame(64, 64, 0)); }),
                  HasSubstr("it is finished"));
    }
  }
}

TEST(VideoWriterTest, FfmpegFailingAtTheEndIsAnErrorFromFinish) {
  test::TempDir bin, dir;
  const FakeFfmpeg fake(bin.path(), 1L << 40, "moov atom not written", false);  // reads all, fails
  VideoWriter writer(dir / "out.mp4", 64, 64, {});
  for (int f = 0; f < 30; ++f) writer.Write(Frame(64, 64, static_cast<uint8_t>(f)));
  EXPECT_THAT(test::ErrorOf([&] { writer.Finish(); }), HasSubstr(": moov atom not written"));
  EXPECT_EQ(dir.CountEntries(), 0);
}

TEST(VideoWriterTest, QueuedFramesAreTheSerialOnesAndAbandoningIsPrompt) {
  ASSERT_FALSE(FindFfmpeg().empty()) << "ffmpeg is needed (scripts/deps installs it)";
  test::TempDir dir;
  for (const int queue : {0, 1, 3}) {
    VideoOptions options;
    options.queue = queue;
    options.encoder_threads = 1;  // x264's output does not depend on the writer; fix its threads
    VideoWriter writer(dir / ("q" + std::to_string(queue) + ".mp4"), 96, 64, options);
    for (int f = 0; f < 40; ++f) {
      Image frame = Frame(96, 64, static_cast<uint8_t>(5 * f));
      for (int x = 0; x < 96; ++x) frame.rgb[3 * (32 * 96 + x)] = static_cast<uint8_t>(x + f);
      if (f % 2 == 0) {
        writer.Write(frame);  // copied into the queue's buffers
      } else {
        writer.Write(std::move(frame));  // its pixels taken
      }
    }
    writer.Finish();
    EXPECT_EQ(writer.frames(), 40);
  }
  EXPECT_EQ(test::ReadBytes(dir / "q1.mp4"), test::ReadBytes(dir / "q0.mp4"));
  EXPECT_EQ(test::ReadBytes(dir / "q3.mp4"), test::ReadBytes(dir / "q0.mp4"));
  EXPECT_EQ(StreamDuration(dir / "q3.mp4", "v:0"), StreamDuration(dir / "q0.mp4", "v:0"));
  // Abandoned with frames queued and ffmpeg busy: ffmpeg is stopped, nothing is left.
  const auto start = std::chrono::steady_clock::now();
  {
    VideoOptions options;
    options.queue = 8;
    options.preset = "veryslow";
    VideoWriter writer(dir / "abandoned.mp4", 1280, 720, options);
    for (int f = 0; f < 24; ++f) writer.Write(Frame(1280, 720, static_cast<uint8_t>(10 * f)));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  EXPECT_FALSE(std::filesystem::exists(dir / "abandoned.mp4"));
  EXPECT_EQ(dir.CountEntries(), 3);  // q0, q1 and q3
  VideoOptions bad;
  bad.queue = -1;
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("queue -1 is outside 0..64"));
  bad = {};
  bad.preset = "fast; rm";
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("is not an x264 preset name"));
}

TEST(ContactSheetTest, TilesAndLabels) {
  const Image sheet = ContactSheet({Frame(40, 30, 100), Frame(40, 30, 200), Frame(40, 30, 50)},
                                   {"a", "bb", "c"}, 2);
  EXPECT_EQ(sheet.width, 80);
  EXPECT_EQ(sheet.height, 60);
  EXPECT_EQ(sheet.Pixel(60, 20)[0], 200);  // second tile, below its label
  EXPECT_EQ(sheet.Pixel(60, 45)[0], 20);   // the empty cell
  int white = 0;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) white += sheet.Pixel(x, y)[0] == 255;
  }
  EXPECT_GT(white, 3);  // the label "a"
}

}  // namespace
}  // namespace facies
