#include "facies/anim/animation_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "facies/anim/animation_export.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/io/mesh_io.h"
#include "facies/rig/expressions.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::HasSubstr;

Animation Smile(double duration = 0.5) {
  Animation animation;
  animation.timeline.duration = duration;
  animation.timeline.fps = 10.0;
  animation.timeline.layers.push_back(
      {"keys",
       LayerMode::kAdditive,
       1.0f,
       {},
       {{"emotion:happiness", {MakeKey(0.0, 0.0f), MakeKey(duration, 0.8f)}}},
       {}});
  return animation;
}

TEST(AnimationFormatsTest, ChoosesByExtensionOrNameAndSaysWhatItKnows) {
  const AnimationFormats formats = AnimationFormats::Builtin();
  EXPECT_EQ(formats.ForPath("a/take.GLB").name(), "glb");
  EXPECT_EQ(formats.ForPath("take.json").name(), "json");
  EXPECT_EQ(formats.Named("arkit").name(), "csv");  // an alias
  EXPECT_THAT(test::ErrorOf([&] { formats.ForPath("take.xyz"); }),
              HasSubstr("take.xyz: unknown animation format '.xyz' (expected .glb, .gltf"));
  EXPECT_THAT(test::ErrorOf([&] { formats.Named("fbx"); }),
              HasSubstr("unknown animation format 'fbx' (expected glb, gltf, json"));
  // The table: one line per format with what it keeps.
  const std::string table = formats.Table();
  EXPECT_THAT(table, HasSubstr("pc2"));
  EXPECT_THAT(table, HasSubstr("read and written"));
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 6);
  // Without the speech module's formats there is no WAV, so no sound is written beside.
  EXPECT_EQ(formats.Find("wav"), nullptr);
}

TEST(AnimationFormatsTest, AddReplacesAFormatOfTheSameName) {
  AnimationFormats formats = AnimationFormats::Builtin();
  int writes = 0;
  AnimationFormat json = formats.Named("json");
  json.write = [&writes](const Animation&, const Rig&, const std::filesystem::path&,
                         const AnimationWriteOptions&) {
    ++writes;
    return std::string("counted");
  };
  formats.Add(json);
  EXPECT_EQ(formats.all().size(), AnimationFormats::Builtin().all().size());
  test::TempDir dir;
  const AnimationWriteSummary summary =
      WriteAnimation(Smile(), DefaultRig(), dir / "x.json", {}, formats);
  EXPECT_EQ(writes, 1);
  EXPECT_EQ(summary.description, "counted");
}

TEST(WriteAnimationTest, TheTimelineReadsBackExactly) {
  test::TempDir dir;
  const Animation smile = Smile();
  const AnimationWriteSummary summary = WriteAnimation(smile, DefaultRig(), dir / "smile.json");
  ASSERT_EQ(summary.files.size(), 1u);
  EXPECT_THAT(summary.description, HasSubstr("1 layers"));
  const Animation back = ReadAnimation(dir / "smile.json", DefaultRig());
  EXPECT_EQ(TimelineToJson(back.timeline), TimelineToJson(smile.timeline));
  EXPECT_TRUE(back.states.empty());
}

TEST(WriteAnimationTest, ArkitCsvRetargetsARigMotionAndReadsBack) {
  test::TempDir dir;
  const AnimationWriteSummary summary = WriteAnimation(Smile(), DefaultRig(), dir / "smile.csv");
  EXPECT_THAT(summary.description, HasSubstr("6 frames at 10 fps, retargeted onto ARKit's"));
  const Animation back = ReadAnimation(dir / "smile.csv", DefaultRig());
  ASSERT_TRUE(IsArkitOnly(back.timeline));
  // The smile's corners come out as mouthSmile, growing with the smile.
  const auto frames = SampleArkitWeights(back.timeline, 10.0);
  ASSERT_EQ(frames.size(), 6u);
  const auto& names = ArkitBlendshapeNames();
  const size_t smile_left = std::find(names.begin(), names.end(), "mouthSmileLeft") - names.begin();
  ASSERT_LT(smile_left, names.size());
  EXPECT_GT(frames.back()[smile_left], frames.front()[smile_left] + 0.2f);
}

TEST(WriteAnimationTest, AnObjSequenceListsItsFramesBeforeWritingThem) {
  test::TempDir dir;
  const Animation smile = Smile(0.2);
  AnimationWriteOptions options;
  options.fps = 10.0;
  const auto outputs =
      AnimationOutputs(smile, DefaultRig(), dir / "seq.obj", options, AnimationFormats::Builtin());
  ASSERT_EQ(outputs.size(), 3u);
  EXPECT_EQ(outputs.front().filename(), "seq_0000.obj");
  int progress = 0;
  options.progress = [&progress](int done, int total) {
    EXPECT_EQ(total, 3);
    progress = done;
  };
  WriteAnimation(smile, DefaultRig(), dir / "seq.obj", options);
  EXPECT_EQ(progress, 3);
  for (const auto& file : outputs) EXPECT_TRUE(std::filesystem::exists(file)) << file;
}

TEST(WriteAnimationTest, APointCacheHoldsEveryFrame) {
  test::TempDir dir;
  WriteAnimation(Smile(0.3), DefaultRig(), dir / "smile.pc2");
  const std::vector<Positions> frames = ReadPointCache(dir / "smile.pc2");
  EXPECT_EQ(frames.size(), 4u);
  EXPECT_THAT(test::ErrorOf([&] { ReadAnimation(dir / "smile.pc2", DefaultRig()); }),
              HasSubstr("smile.pc2: facies writes pc2 animations but does not read them"));
}

TEST(WriteAnimationTest, GltfTargetsAreTheRigsOrArkitsOrBaked) {
  test::TempDir dir;
  AnimationWriteOptions options;
  EXPECT_THAT(WriteAnimation(Smile(), DefaultRig(), dir / "a.glb", options).description,
              HasSubstr("params morph targets"));
  options.targets = "arkit";
  EXPECT_THAT(WriteAnimation(Smile(), DefaultRig(), dir / "b.glb", options).description,
              HasSubstr("52 ARKit morph targets"));
  // Only the ARKit shapes that a smile retargets onto, and in 16-bit steps.
  options.only_moved_targets = true;
  options.quantize = true;
  const std::string lean =
      WriteAnimation(Smile(), DefaultRig(), dir / "lean.glb", options).description;
  EXPECT_THAT(lean, HasSubstr("ARKit morph targets (the ones it moves; "));
  EXPECT_THAT(lean, HasSubstr("quantized"));
  EXPECT_LT(std::filesystem::file_size(dir / "lean.glb"),
            std::filesystem::file_size(dir / "b.glb"));
  EXPECT_LT(ReadMesh(dir / "lean.glb").morph_targets.size(), 52u);
  options.only_moved_targets = false;
  options.quantize = false;
  options.targets = "baked";
  EXPECT_THAT(WriteAnimation(Smile(0.2), DefaultRig(), dir / "c.glb", options).description,
              HasSubstr("3 baked morph targets"));
  options.targets = "blend";
  EXPECT_THAT(test::ErrorOf([&] { WriteAnimation(Smile(), DefaultRig(), dir / "d.glb", options); }),
              HasSubstr("targets: unknown value 'blend'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "d.glb"));
  // What was written plays back as the same motion.
  const Animation back = ReadAnimation(dir / "b.glb", DefaultRig());
  EXPECT_TRUE(IsArkitOnly(back.timeline));
}

}  // namespace
}  // namespace facies
