// Every JSON format facies reads follows the same rules (docs/formats.md, "Reading rules"):
// errors name the file and the path to the field with what was expected and what the file has,
// and one version rule (1..current; newer: "upgrade facies").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "facies/anim/scene.h"
#include "facies/anim/timeline_io.h"
#include "facies/capture/capture_project.h"
#include "facies/core/io/obj.h"
#include "facies/model/surface_io.h"
#include "facies/rig/example_shapes.h"
#include "facies/rig/rig_spec.h"
#include "facies/speech/spoken_scene.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

std::string Newer(const std::string& file, const std::string& field, int version) {
  return file + ": " + field + ": written by a newer facies (version " + std::to_string(version) +
         "; this one reads up to 1): upgrade facies";
}

TEST(ReadingRulesTest, Rig) {
  EXPECT_EQ(ErrorOf([] { ParseRigSpec(R"({"facies_rig": 2})", "r.json"); }),
            Newer("r.json", "facies_rig", 2));
  EXPECT_EQ(ErrorOf([] { ParseRigSpec(R"({"facies_rig": 1.0})", "r.json"); }),
            "r.json: facies_rig: expected a version number from 1 to 1, got 1.0");
  EXPECT_EQ(ErrorOf([] { ParseRigSpec(R"({"facies_rig": 1, "jaw": 5})", "r.json"); }),
            "r.json: jaw: expected an object, got 5");
}

TEST(ReadingRulesTest, Scene) {
  EXPECT_EQ(ErrorOf([] { SceneFromJson(R"({"facies_scene": 2, "duration": 1})", "s.json"); }),
            Newer("s.json", "facies_scene", 2));
  EXPECT_EQ(ErrorOf([] { SceneFromJson(R"({"facies_scene": -1, "duration": 1})", "s.json"); }),
            "s.json: facies_scene: expected a version number from 1 to 1, got -1");
  EXPECT_EQ(ErrorOf([] {
              SceneFromJson(R"({"facies_scene": 1, "duration": 1,
                  "emotions": [{"emotion": "happiness", "start": 0, "end": "x"}]})",
                            "s.json");
            }),
            "s.json: emotions[0].end: expected finite seconds, got \"x\"");
  EXPECT_EQ(ErrorOf([] {
              SceneFromJson(R"({"facies_scene": 1, "duration": 1, "blinks": {"seed": -3}})",
                            "s.json");
            }),
            "s.json: blinks.seed: expected a whole number >= 0, got -3");
  // The "say" lines of a scene.
  EXPECT_EQ(ErrorOf([] { ParseSceneLines(R"({"say": [{"text": "a", "rate": 1.5}]})", "s.json"); }),
            "s.json: say[0].rate: expected a whole number in [-2147483648, 2147483647], got 1.5");
}

TEST(ReadingRulesTest, Timeline) {
  EXPECT_EQ(ErrorOf([] {
              TimelineFromJson(R"({"facies_timeline": 2, "duration": 1, "layers": []})", "t.json");
            }),
            Newer("t.json", "facies_timeline", 2));
  EXPECT_EQ(ErrorOf([] {
              TimelineFromJson(R"({"facies_timeline": 1, "duration": 1, "layers": [{"tracks":
                  [{"name": "jaw_open", "keys": [{"t": 0, "v": true}]}]}]})",
                               "t.json");
            }),
            "t.json: layers[0].tracks[0] ('jaw_open').keys[0].v: expected a finite number, got "
            "true");
  EXPECT_EQ(ErrorOf([] {
              TimelineFromJson(R"({"facies_timeline": 1, "duration": 1, "layers": [],
                  "key_states": {"ease": "fast", "keys": []}})",
                               "t.json");
            }),
            "t.json: key_states.ease: expected one of linear, cubic, got \"fast\"");
}

TEST(ReadingRulesTest, CaptureProject) {
  EXPECT_EQ(ErrorOf([] { ParseCaptureProject(R"({"facies_capture": 2})", "c.json", "."); }),
            Newer("c.json", "facies_capture", 2));
  EXPECT_EQ(ErrorOf([] {
              ParseCaptureProject(
                  R"({"facies_capture": 1, "photos": [{"points": {"nose_tip": [1]}}]})", "c.json",
                  ".");
            }),
            "c.json: photos[0].points.nose_tip: expected 2 numbers, got [1]");
  EXPECT_EQ(ErrorOf([] {
              ParseCaptureProject(R"({"facies_capture": 1, "photos": [{"points": {}}],
                  "options": {"refine": "yes"}})",
                                  "c.json", ".");
            }),
            "c.json: options.refine: expected true or false, got \"yes\"");
}

TEST(ReadingRulesTest, Surface) {
  EXPECT_EQ(ErrorOf([] { SurfaceFromJson(R"({"facies_nurbs": 2})", "n.json"); }),
            Newer("n.json", "facies_nurbs", 2));
  EXPECT_EQ(ErrorOf([] { SurfaceFromJson(R"({"facies_implicit": "1"})", "i.json"); }),
            "i.json: facies_implicit: expected a version number from 1 to 1, got \"1\"");
  EXPECT_EQ(ErrorOf([] {
              SurfaceFromJson(R"({"facies_implicit": 1, "shape": {"union": [
                  {"sphere": {"centre": [0, 0, 0], "radius": 1}},
                  {"sphere": {"centre": [0, 0, 0], "radius": "big"}}]},
                  "grid": {"min": [-2, -2, -2], "max": [2, 2, 2], "spacing": 0.5}})",
                              "s.json");
            }),
            "s.json: shape.union[1].sphere.radius: expected a number within +-1e+06, got \"big\"");
}

TEST(ReadingRulesTest, MeshRecord) {
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(ErrorOf([&] { ReadObjFromString("# facies {\"facies\":2}\n" + mesh, "r.obj"); }),
            Newer("r.obj: facies record", "facies", 2));
  EXPECT_EQ(ErrorOf([&] {
              ReadObjFromString(
                  "# facies {\"facies\":1,\"landmarks\":[{\"name\":\"a\",\"vertex\":-1}]}\n" + mesh,
                  "r.obj");
            }),
            "r.obj: facies record: landmarks[0].vertex: expected a whole number in [0, "
            "2147483647], got -1");
}

TEST(ReadingRulesTest, ExampleShapeIndex) {
  const std::string data(3 * 3 * sizeof(float), '\0');
  EXPECT_EQ(ErrorOf([&] {
              ParseExampleShapes(R"({"shape": [1, 3, 3], "shapes": [""]})", data, "x.json", 3);
            }),
            "x.json: shapes[0]: expected a name of 1 to 100 characters, got \"\"");
  EXPECT_EQ(ErrorOf([&] {
              ParseExampleShapes(R"({"shape": [1.5, 3, 3], "shapes": ["a"]})", data, "x.json", 3);
            }),
            "x.json: shape[0]: expected a whole number in [1, 10000], got 1.5");
}

}  // namespace
}  // namespace facies
