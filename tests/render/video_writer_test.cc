#include "facies/render/video_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "facies/render/contact_sheet.h"
#include "support/ffprobe.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;
using test::StreamDuration;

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
