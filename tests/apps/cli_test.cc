// The facies program as a user runs it: exit codes, messages, files written or not.
#include "support/cli.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>

#include "facies/core/io/mesh_io.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using test::CliRun;
using test::Facies;

TEST(CliTest, VersionAndHelp) {
  test::TempDir dir;
  const CliRun version = Facies("--version", dir);
  EXPECT_EQ(version.code, 0);
  EXPECT_THAT(version.out, StartsWith("facies 0."));
  const CliRun help = Facies("--help", dir);
  EXPECT_EQ(help.code, 0);
  for (const char* verb : {"info", "convert", "head"}) EXPECT_THAT(help.out, HasSubstr(verb));
  EXPECT_EQ(Facies("convert --help", dir).code, 0);
}

TEST(CliTest, UsageErrorsExitTwo) {
  test::TempDir dir;
  EXPECT_EQ(Facies("", dir).code, 2);
  EXPECT_EQ(Facies("frobnicate", dir).code, 2);
  const CliRun head = Facies("head", dir);
  EXPECT_EQ(head.code, 2);
  EXPECT_THAT(head.err, HasSubstr("--output is required"));
  EXPECT_EQ(Facies("head --identity-seed 1 --identity 1,2 -o x.glb", dir).code, 2);
  EXPECT_EQ(dir.CountEntries(), 0);
}

// A build without an optional module (FACIES_WITH_*) lists the verbs it left out in --help and
// answers each with a usage error naming the option that brings it back; a full build has all.
TEST(CliTest, VerbsLeftOutOfTheBuildNameTheirOption) {
  test::TempDir dir;
  int left_out = 0;
  for (const char* verb : {"rig calibrate", "animate", "render", "sheet", "say", "voices",
                           "calibrate", "triangulate", "reconstruct"}) {
    if (test::InThisBuild(verb)) continue;
    ++left_out;
    const CliRun run = Facies(std::string(verb) + " --help", dir);
    EXPECT_EQ(run.code, 2) << verb;
    EXPECT_THAT(run.err,
                HasSubstr("' is not in this build of facies (configure with -DFACIES_WITH_"))
        << verb;
  }
  const bool full = FACIES_WITH_SPEECH && FACIES_WITH_RENDER && FACIES_WITH_CAPTURE;
  EXPECT_EQ(left_out == 0, full);
  const CliRun help = Facies("--help", dir);
  EXPECT_EQ(help.out.find("Left out of this build") == std::string::npos, full) << help.out;
  EXPECT_EQ(dir.CountEntries(), 0);
}

TEST(CliTest, InfoDescribesTheBuiltInHead) {
  test::TempDir dir;
  const CliRun info = Facies("info --landmarks", dir);
  EXPECT_EQ(info.code, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("vertices    26,719"));
  EXPECT_THAT(info.out, HasSubstr("25,836 quads"));
  EXPECT_THAT(info.out, HasSubstr("gums_and_tongue"));
  EXPECT_THAT(info.out, HasSubstr("left_eye_outer_corner"));
  EXPECT_THAT(info.out, HasSubstr("units       centimetres"));
}

TEST(CliTest, HeadWritesTheHeadAndNewIdentities) {
  test::TempDir dir;
  const CliRun neutral = Facies("head -o neutral.glb", dir);
  ASSERT_EQ(neutral.code, 0) << neutral.err;
  EXPECT_THAT(neutral.out, HasSubstr("wrote neutral.glb"));
  const Mesh head = ReadMesh(dir / "neutral.glb");
  EXPECT_EQ(head.NumVertices(), 26719);
  EXPECT_EQ(head.landmarks.size(), 68u);
  ASSERT_EQ(Facies("head --identity-seed 7 -o seven.ply", dir).code, 0);
  ASSERT_EQ(Facies("head --identity 1.5,-1 -o weights.obj", dir).code, 0);
  const Mesh seven = ReadMesh(dir / "seven.ply"), weights = ReadMesh(dir / "weights.obj");
  EXPECT_NE(DescribeDifference(head, seven), "");
  EXPECT_NE(DescribeDifference(head, weights), "");
  EXPECT_EQ(seven.parts, head.parts);
}

TEST(CliTest, HeadTakesConformationParameters) {
  test::TempDir dir;
  CliRun run = Facies("head --list-params", dir);
  EXPECT_EQ(run.code, 0);
  EXPECT_THAT(run.out, HasSubstr("jaw_width"));
  run = Facies("head --identity-seed 3 --param jaw_width=1.1,nose_length=0.9 -o shaped.glb", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 conformation parameters"));
  run = Facies("head --param jaw_widht=1.1 -o bad.glb", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("did you mean 'jaw_width'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.glb"));
  run = Facies("head --param jaw_width=2 -o bad.glb", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("outside"));
}

TEST(CliTest, SurfacesAndVoxels) {
  test::TempDir dir;
  CliRun run =
      Facies("surface '" FACIES_SOURCE_DIR "/examples/surfaces/snowman.json' -o snow.obj", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  run = Facies("surface '" FACIES_SOURCE_DIR "/examples/surfaces/sphere.json' -o sphere.ply", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  run = Facies("surface '" FACIES_SOURCE_DIR "/examples/surfaces/bump.json' -o bump.obj", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  run = Facies("surface '" FACIES_SOURCE_DIR
               "/examples/surfaces/sphere.json' --tolerance 0.001 -o fine.obj",
               dir);
  ASSERT_EQ(run.code, 0) << run.err;
  run = Facies("surface '" FACIES_SOURCE_DIR
               "/examples/surfaces/snowman.json' --tolerance 0.01 -o no.obj",
               dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("a tolerance applies to NURBS surfaces"));
  test::WriteText(dir / "bad.json", R"({"facies_implicit": 1, "grid": {"min": [-1, -1, -1],
    "max": [1, 1, 1], "spacing": 0.1}, "shape": {"sphere": {"centre": [0, 0], "radius": 1}}})");
  run = Facies("surface bad.json -o bad.obj", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("bad.json: shape.sphere.centre: expected [x, y, z]"));
  test::WriteText(dir / "knots.json", R"({"facies_nurbs": 1, "degree": [1, 1], "count": [2, 2],
    "knots_u": [0, 0, 1], "knots_v": [0, 0, 1, 1], "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]})");
  run = Facies("surface knots.json -o k.obj", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("knots.json: knots_u: expected 4 knots"));
  run = Facies("voxelize sphere.ply --size 32 -o sphere.nrrd", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(test::ReadBytes(dir / "sphere.nrrd"), StartsWith("NRRD0004\n"));
  run = Facies("voxelize sphere.ply --size 32 -o again.obj", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  run = Facies("voxelize sphere.ply --size 32 --unsigned --shell 0.5 -o shell.obj", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.obj"));
  // A hierarchical fit reads back, tessellated adaptively too.
  run = Facies("fit-nurbs --count 8x8 --refine 0.5 -o face.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("overlays"));
  std::string text = test::ReadBytes(dir / "face.json");
  run = Facies("surface face.json -o face.obj", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  text.replace(text.find("\"tessellation\""), 14, "\"tessellation\": {\"tolerance\": 0.05}, \"x\"");
  test::WriteText(dir / "adaptive.json", text);
  run = Facies("surface adaptive.json -o adaptive.obj", dir);
  EXPECT_EQ(run.code, 0) << run.err;
  text.replace(text.find("\"rect\""), 6, "\"rectangle\"");
  test::WriteText(dir / "broken.json", text);
  run = Facies("surface broken.json -o broken.obj", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("broken.json: overlays[0].rect: missing (expected numbers)"));
}

TEST(CliTest, ConvertAndItsErrors) {
  test::TempDir dir;
  ASSERT_EQ(Facies("head -o h.obj", dir).code, 0);
  const CliRun convert = Facies("convert h.obj h.ply", dir);
  EXPECT_EQ(convert.code, 0) << convert.err;
  EXPECT_EQ(DescribeDifference(ReadMesh(dir / "h.obj"), ReadMesh(dir / "h.ply")), "");
  const int entries = dir.CountEntries();

  const CliRun missing = Facies("convert nope.obj x.glb", dir);
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err, "facies: error: nope.obj: no such file\n");
  const CliRun folder = Facies("convert h.obj no/where.glb", dir);
  EXPECT_EQ(folder.code, 1);
  EXPECT_THAT(folder.err, HasSubstr("the folder 'no' does not exist"));
  const CliRun same = Facies("convert h.ply ./h.ply", dir);
  EXPECT_EQ(same.code, 1);
  EXPECT_THAT(same.err, HasSubstr("refusing to overwrite the input file"));
  const CliRun format = Facies("convert h.obj h.stl", dir);
  EXPECT_EQ(format.code, 1);
  EXPECT_THAT(format.err, HasSubstr("unknown mesh format '.stl'"));
  test::WriteText(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 2\n");
  const CliRun broken = Facies("convert broken.ply out.glb", dir);
  EXPECT_EQ(broken.code, 1);
  EXPECT_EQ(std::count(broken.err.begin(), broken.err.end(), '\n'), 1) << broken.err;
  EXPECT_EQ(Facies("info broken.ply", dir).code, 1);
  EXPECT_EQ(dir.CountEntries(), entries + 1);  // only broken.ply was added
}

TEST(CliTest, PoseAndRigVerbs) {
  test::TempDir dir;
  const CliRun pose =
      Facies("pose --emotion happiness=0.8 --au L2=C --muscle jaw_open=0.2 -o happy.glb", dir);
  ASSERT_EQ(pose.code, 0) << pose.err;
  const Mesh happy = ReadMesh(dir / "happy.glb");
  EXPECT_EQ(happy.NumVertices(), 26719);

  const CliRun typo = Facies("pose --muscle zygomaticus_majr_left=0.5 -o x.obj", dir);
  EXPECT_EQ(typo.code, 1);
  EXPECT_THAT(typo.err, HasSubstr("did you mean 'zygomaticus_major_left'"));
  const CliRun range = Facies("pose --au 12=1.5 -o x.obj", dir);
  EXPECT_EQ(range.code, 1);
  EXPECT_THAT(range.err, HasSubstr("use --clamp"));
  EXPECT_EQ(Facies("pose --au 12=1.5 --clamp -o clamped.obj", dir).code, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.obj"));

  const CliRun info = Facies("rig info", dir);
  EXPECT_EQ(info.code, 0);
  for (const char* name :
       {"orbicularis_oris", "jaw_open", "eyelid_blink_left", "mouthSmileLeft", "contempt"}) {
    EXPECT_THAT(info.out, HasSubstr(name));
  }
  const CliRun shapes = Facies("rig blendshapes -o head_arkit.glb", dir);
  ASSERT_EQ(shapes.code, 0) << shapes.err;
  EXPECT_EQ(ReadMesh(dir / "head_arkit.glb").morph_targets.size(), 52u);
  EXPECT_EQ(Facies("rig blendshapes -o shapes.obj", dir).code, 1);

  test::WriteText(dir / "bad_rig.json", R"({"facies_rig": 1, "muscles": []})");
  const CliRun bad = Facies("pose --rig bad_rig.json -o y.obj", dir);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("bad_rig.json: jaw: missing"));
}

TEST(CliTest, RenderAndSheet) {
  if (!test::InThisBuild("render") || !test::InThisBuild("sheet")) GTEST_SKIP() << "left out";
  test::TempDir dir;
  const CliRun still =
      Facies("render --emotion happiness --camera three-quarter --size 160x120 -o face.png", dir);
  ASSERT_EQ(still.code, 0) << still.err;
  EXPECT_THAT(still.out, HasSubstr("160x120, phong, three-quarter-left camera"));
  test::WriteText(dir / "scene.json", R"({"facies_scene": 1, "duration": 0.5, "fps": 10,
    "emotions": [{"emotion": "surprise", "start": 0, "end": 0.5}]})");
  const CliRun video = Facies("render scene.json --size 96x64 -o clip.mp4", dir);
  ASSERT_EQ(video.code, 0) << video.err;
  EXPECT_THAT(video.out, HasSubstr("6 frames"));
  EXPECT_THAT(video.err,
              HasSubstr("render: 100% (6/6 frames"));  // not a terminal: one line per 10%
  EXPECT_EQ(Facies("sheet --au 1,2,26 --size 64 -o aus.png", dir).code, 0);
  const CliRun direct = Facies("sheet --param direct --size 32 -o direct.png", dir);
  ASSERT_EQ(direct.code, 0) << direct.err;
  EXPECT_THAT(direct.out, HasSubstr("14 renders"));  // 7 two-sided direct parameters
  const int entries = dir.CountEntries();
  for (const char* bad :
       {"render --camera top -o a.png", "render --shading toon -o a.png",
        "render --size 10x10 -o a.png", "render -o a.jpg", "render --size 64x64 -o no/where.png",
        "render -o b.mp4", "sheet --au 1 --emotion anger -o s.png",
        "sheet --param nose_wiggle -o s.png"}) {
    const CliRun run = Facies(bad, dir);
    EXPECT_EQ(run.code, 1) << bad << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << bad << ": " << run.err;
  }
  EXPECT_EQ(dir.CountEntries(), entries);  // no partial output
}

TEST(CliTest, AnimateWritesEveryFormat) {
  if (!test::InThisBuild("animate")) GTEST_SKIP() << "left out of this build";
  test::TempDir dir;
  test::WriteText(dir / "scene.json", R"({"facies_scene": 1, "duration": 1, "fps": 4,
    "emotions": [{"emotion": "surprise", "start": 0, "end": 1}], "blinks": true})");
  for (const char* out : {"a.glb", "a.json", "a.pc2", "seq.obj"}) {
    const CliRun run = Facies(std::string("animate scene.json -o ") + out, dir);
    EXPECT_EQ(run.code, 0) << out << ": " << run.err;
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "seq_0004.obj"));
  EXPECT_EQ(Facies("animate a.json -o b.glb", dir).code, 0);
  EXPECT_EQ(Facies("animate a.glb -o c.json", dir).code, 0);
  // Muscle and emotion tracks are retargeted onto ARKit's shapes for a Live Link CSV.
  const CliRun csv = Facies("animate scene.json -o a.csv", dir);
  EXPECT_EQ(csv.code, 0) << csv.err;
  EXPECT_THAT(csv.out, HasSubstr("retargeted onto ARKit's shapes"));
  EXPECT_THAT(test::ReadBytes(dir / "a.csv"), HasSubstr("BrowInnerUp"));
  test::WriteText(dir / "bad.json",
                  R"({"facies_scene": 1, "duration": 1, "keys": {"jaw_opn": [[0, 1]]}})");
  const CliRun bad = Facies("animate bad.json -o bad.glb", dir);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("did you mean 'jaw_open'"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.glb"));
  EXPECT_EQ(Facies("animate scene.json -o a.fbx", dir).code, 1);
}

TEST(CliTest, AnimateWritesLeanGltf) {
  if (!test::InThisBuild("animate")) GTEST_SKIP() << "left out of this build";
  test::TempDir dir;
  test::WriteText(dir / "scene.json", R"({"facies_scene": 1, "duration": 1, "fps": 4,
    "emotions": [{"emotion": "happiness", "start": 0, "end": 1}]})");
  const CliRun all = Facies("animate scene.json --targets arkit -o all.glb", dir);
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_THAT(all.out, HasSubstr("52 ARKit morph targets"));
  // Only the shapes a smile moves, as 16-bit displacements.
  const CliRun lean = Facies("animate scene.json --targets arkit,used --quantize -o lean.glb", dir);
  ASSERT_EQ(lean.code, 0) << lean.err;
  EXPECT_THAT(lean.out, HasSubstr("(the ones it moves; "));
  EXPECT_THAT(lean.out, HasSubstr("quantized"));
  const size_t kept = ReadMesh(dir / "lean.glb").morph_targets.size();
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, 52u);
  EXPECT_LT(std::filesystem::file_size(dir / "lean.glb"),
            std::filesystem::file_size(dir / "all.glb"));
  // "used" alone keeps the default set.
  EXPECT_EQ(Facies("animate scene.json --targets used -o used.glb", dir).code, 0);
  const CliRun bad = Facies("animate scene.json --targets arkit,some -o bad.glb", dir);
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err,
              HasSubstr("--targets: unknown value 'some' (expected params, arkit or baked)"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.glb"));
}

}  // namespace
}  // namespace facies
