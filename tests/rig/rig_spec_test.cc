#include "facies/rig/rig_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "support/test_meshes.h"

namespace facies {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json MinimalRig() {
  return json::parse(R"({
    "facies_rig": 1, "name": "test",
    "jaw": {"pivot_left": {"landmark": "jaw_left_0"}, "pivot_right": {"landmark": "jaw_right_0"},
            "max_open_deg": 20, "max_forward": 0.05, "max_side": 0.05},
    "muscles": [
      {"name": "zyg_left", "type": "linear", "mirror": true,
       "bone": {"landmark": "jaw_left_1", "offset": [-0.1, 0.1, 0.0]},
       "skin": {"landmark": "left_mouth_corner"},
       "zone_angle_deg": 30, "rs": 1.0, "rf": 1.3, "max_pull": 0.1},
      {"name": "ring", "type": "sphincter", "centre": {"landmark": "upper_lip_inner_center"},
       "semi_a": 0.3, "semi_b": 0.2, "region": "upper_lip"}
    ],
    "action_units": {"12": {"zyg_left": 1, "zyg_right": 1}}
  })");
}

std::string ErrorOf(const json& rig) {
  return test::ErrorOf([&] { ParseRigSpec(rig.dump(), "r.json"); });
}

TEST(RigSpecTest, ParsesAndMirrors) {
  const RigSpec spec = ParseRigSpec(MinimalRig().dump(), "r.json");
  ASSERT_EQ(spec.muscles.size(), 3u);
  EXPECT_EQ(spec.muscles[1].name, "zyg_right");
  const LinearMuscleSpec& twin = std::get<LinearMuscleSpec>(spec.muscles[1].kind);
  EXPECT_EQ(twin.bone.landmark, "jaw_right_1");
  EXPECT_EQ(twin.bone.offset, Vec3f(0.1f, 0.1f, 0.0f));
  EXPECT_TRUE(spec.muscles[2].Is<SphincterMuscleSpec>());
  EXPECT_STREQ(spec.muscles[2].type(), "sphincter");
  EXPECT_EQ(spec.muscles[2].region, MuscleRegion::kUpperLip);
  EXPECT_EQ(spec.action_units.at(0).first, "12");
  EXPECT_EQ(MirrorName("eye_left_yaw"), "eye_right_yaw");
  EXPECT_EQ(MirrorName("procerus"), "");
}

TEST(RigSpecTest, ErrorsNameTheMuscleAndField) {
  json missing = MinimalRig();
  missing["muscles"][0].erase("rf");
  EXPECT_EQ(
      ErrorOf(missing),
      "r.json: muscles[0] (muscle 'zyg_left').rf: missing (expected finite face-scale units)");

  json order = MinimalRig();
  order["muscles"][0]["rf"] = 0.9;
  EXPECT_EQ(ErrorOf(order),
            "r.json: muscles[0] (muscle 'zyg_left').rf: must be greater than rs (1.000000)");

  json zero = MinimalRig();
  zero["muscles"][0]["bone"] = zero["muscles"][0]["skin"];
  EXPECT_THAT(ErrorOf(zero), HasSubstr("muscle 'zyg_left').skin: the muscle has zero length"));

  for (double angle : {0.0, 95.0}) {
    json zone = MinimalRig();
    zone["muscles"][0]["zone_angle_deg"] = angle;
    EXPECT_THAT(ErrorOf(zone),
                HasSubstr("muscle 'zyg_left').zone_angle_deg: expected degrees in (0, 90], got "))
        << angle;
  }

  json type = MinimalRig();
  type["muscles"][1]["type"] = "spiral";
  EXPECT_EQ(ErrorOf(type),
            "r.json: muscles[1] (muscle 'ring').type: expected one of linear, sphincter, sheet, "
            "roll, got \"spiral\"");

  json twice = MinimalRig();
  twice["muscles"][1]["name"] = "zyg_right";
  EXPECT_THAT(ErrorOf(twice), HasSubstr("muscle 'zyg_right' is defined twice"));

  json version = MinimalRig();
  version["facies_rig"] = 7;
  EXPECT_EQ(ErrorOf(version),
            "r.json: facies_rig: written by a newer facies (version 7; this one reads up to 1): "
            "upgrade facies");
  version["facies_rig"] = 0;
  EXPECT_EQ(ErrorOf(version), "r.json: facies_rig: expected a version number from 1 to 1, got 0");

  EXPECT_THAT(test::ErrorOf([] { ParseRigSpec("{oops", "bad.json"); }),
              HasSubstr("bad.json: not valid JSON"));
}

json WithDirect() {
  json rig = MinimalRig();
  rig["direct"] = json::parse(R"([
    {"name": "brow_arch_left", "mirror": true, "centre": {"landmark": "left_brow_center"},
     "radii": [0.1, 0.1, 0.2], "falloff": 2.5, "translate": [0.01, 0.08, 0]},
    {"name": "mouth_width", "centre": {"landmark": "upper_lip_inner_center"},
     "radii": [0.3, 0.2, 0.3], "scale": [0.1, 0, 0], "symmetric": true, "region": "upper_lip"}
  ])");
  return rig;
}

TEST(RigSpecTest, DirectParametersParseAndMirror) {
  const RigSpec spec = ParseRigSpec(WithDirect().dump(), "r.json");
  ASSERT_EQ(spec.direct.size(), 3u);
  EXPECT_EQ(spec.direct[1].name, "brow_arch_right");
  EXPECT_EQ(spec.direct[1].centre.landmark, "right_brow_center");
  EXPECT_EQ(spec.direct[1].translate, Vec3f(-0.01f, 0.08f, 0.0f));
  EXPECT_EQ(spec.direct[0].min, -1.0f);
  EXPECT_EQ(spec.direct[2].pivot.landmark, "upper_lip_inner_center");  // defaults to the centre
  EXPECT_TRUE(spec.direct[2].symmetric);
  EXPECT_EQ(spec.direct[2].region, MuscleRegion::kUpperLip);
  EXPECT_EQ(spec.direct[2].falloff, 2.0f);
}

TEST(RigSpecTest, DirectParameterErrorsNameTheParameterAndField) {
  auto with = [](const char* field, const json& value) {
    json rig = WithDirect();
    rig["direct"][0][field] = value;
    return ErrorOf(rig);
  };
  EXPECT_EQ(with("falloff", 1.0),
            "r.json: direct[0] (parameter 'brow_arch_left').falloff: expected a number > 1, got "
            "1.0");
  EXPECT_THAT(with("radii", json::array({0.1, -0.1, 0.2})), HasSubstr("radii: must be positive"));
  EXPECT_THAT(with("radii", "wide"), HasSubstr("radii: expected [x, y, z]"));
  EXPECT_THAT(with("translate", json::array({0, 0, 0})), HasSubstr("needs a translate or a scale"));
  EXPECT_THAT(with("min", 2.0), HasSubstr("min: must be below max"));
  EXPECT_THAT(with("name", "brow_arch"), HasSubstr("mirror: the name has no 'left' or 'right'"));
  json twice = WithDirect();
  twice["direct"][1]["name"] = "brow_arch_right";
  EXPECT_THAT(ErrorOf(twice), HasSubstr("direct parameter 'brow_arch_right' is defined twice"));
  json missing = WithDirect();
  missing["direct"][1].erase("centre");
  EXPECT_EQ(ErrorOf(missing),
            "r.json: direct[1] (parameter 'mouth_width').centre: missing (expected "
            "{\"landmark\": name, \"offset\": [x, y, z]})");
}

// The reach of the tongue, eyes and head: optional, defaulting to the built-in head's, written
// only where a rig changes it (so older files read and write as before).
TEST(RigSpecTest, StageLimitsReadAndWriteBack) {
  const RigSpec plain = ParseRigSpec(MinimalRig().dump(), "r.json");
  EXPECT_TRUE(plain.head == HeadSpec{});
  EXPECT_TRUE(plain.eyes == EyesSpec{});
  EXPECT_TRUE(plain.tongue == TongueSpec{});
  const json plain_out = json::parse(FormatRigSpec(plain));
  for (const char* stage : {"head", "eyes", "tongue"}) EXPECT_FALSE(plain_out.contains(stage));

  json rig = MinimalRig();
  rig["head"] = {{"max_yaw_deg", 45}};
  rig["eyes"] = {{"max_pitch_deg", 20}, {"max_wide_deg", 8}};
  rig["tongue"] = {{"max_out", 0.2}};
  const RigSpec spec = ParseRigSpec(rig.dump(), "r.json");
  EXPECT_EQ(spec.head.max_yaw_deg, 45.0f);
  EXPECT_EQ(spec.head.max_pitch_deg, 20.0f);  // the default
  EXPECT_EQ(spec.eyes.max_pitch_deg, 20.0f);
  EXPECT_EQ(spec.eyes.max_wide_deg, 8.0f);
  EXPECT_EQ(spec.eyes.max_yaw_deg, 30.0f);
  EXPECT_EQ(spec.tongue.max_out, 0.2f);
  const RigSpec again = ParseRigSpec(FormatRigSpec(spec), "written.json");
  EXPECT_TRUE(again.head == spec.head);
  EXPECT_TRUE(again.eyes == spec.eyes);
  EXPECT_TRUE(again.tongue == spec.tongue);

  json bad = MinimalRig();
  bad["head"] = {{"max_roll_deg", 0}};
  EXPECT_EQ(ErrorOf(bad), "r.json: head.max_roll_deg: expected degrees in (0, 90], got 0");
  bad = MinimalRig();
  bad["tongue"] = {{"max_out", 2}};
  EXPECT_EQ(ErrorOf(bad), "r.json: tongue.max_out: expected face-scale units in (0, 1], got 2");
  bad = MinimalRig();
  bad["eyes"] = {{"max_yaw_deg", "far"}};
  EXPECT_EQ(ErrorOf(bad), "r.json: eyes.max_yaw_deg: expected degrees in (0, 90], got \"far\"");
}

// Passive tissue names its drivers; a mirrored twin is driven by the drivers' twins.
TEST(RigSpecTest, DrivenTissueReadsMirrorsAndWritesBack) {
  json rig = MinimalRig();
  json tissue = rig["muscles"][0];
  tissue["name"] = "cheek_tissue_left";
  tissue["mirror"] = true;
  tissue["driven_by"] = {{"zyg_left", 1.0}, {"ring", 0.5}};
  rig["muscles"].push_back(tissue);
  const RigSpec spec = ParseRigSpec(rig.dump(), "r.json");
  const MuscleSpec& left = spec.muscles[spec.muscles.size() - 2];
  const MuscleSpec& right = spec.muscles.back();
  EXPECT_EQ(right.name, "cheek_tissue_right");
  ASSERT_EQ(left.driven_by.size(), 2u);
  using Drivers = std::vector<std::pair<std::string, float>>;
  Drivers twin = right.driven_by;
  std::sort(twin.begin(), twin.end());
  EXPECT_EQ(twin, (Drivers{{"ring", 0.5f}, {"zyg_right", 1.0f}}));  // a midline driver stays
  const RigSpec again = ParseRigSpec(FormatRigSpec(spec), "written.json");
  EXPECT_TRUE(again.muscles == spec.muscles);
  rig["muscles"].back()["driven_by"] = {{"zyg_left", "much"}};
  EXPECT_NE(ErrorOf(rig).find("driven_by.zyg_left"), std::string::npos) << ErrorOf(rig);
}

// The lids' behaviour (what the calibration fits) reads and writes back, each field checked.
TEST(RigSpecTest, LidFieldsReadAndWriteBack) {
  json rig = MinimalRig();
  rig["eyes"] = {{"upper_follow_down", 0.8}, {"blink_medial", 0.01}, {"squint_lower", 0.3}};
  const RigSpec spec = ParseRigSpec(rig.dump(), "r.json");
  EXPECT_EQ(spec.eyes.upper_follow_down, 0.8f);
  EXPECT_EQ(spec.eyes.blink_medial, 0.01f);
  EXPECT_EQ(spec.eyes.squint_lower, 0.3f);
  EXPECT_EQ(spec.eyes.upper_follow_up, EyesSpec{}.upper_follow_up);  // the default
  const RigSpec again = ParseRigSpec(FormatRigSpec(spec), "written.json");
  EXPECT_TRUE(again.eyes == spec.eyes);

  json bad = MinimalRig();
  bad["eyes"] = {{"blink_upper_share", 1.5}};
  EXPECT_EQ(ErrorOf(bad), "r.json: eyes.blink_upper_share: expected a share in [0, 1], got 1.5");
  bad["eyes"] = {{"squint_medial", -0.1}};
  EXPECT_EQ(ErrorOf(bad),
            "r.json: eyes.squint_medial: expected face-scale units in [0, 0.2], got -0.1");
}

}  // namespace
}  // namespace facies
