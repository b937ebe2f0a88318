// The calibration of the default rig: the shipped file is what the calibration gives, and it
// moves the face closer to every measured shape it fits.
#include "facies/calibrate/rig_calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "facies/model/ict_head.h"
#include "facies/rig/rig_spec.h"
#include "support/default_rig.h"

namespace facies {
namespace {

const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

const std::vector<ExampleShape>& Examples() {
  static const std::vector<ExampleShape> examples =
      ReadExampleShapes(kData / "ict-facekit" / "expression_shapes.json", test::BuiltinHead());
  return examples;
}

void ExpectNear(float shipped, float calibrated, const std::string& what) {
  EXPECT_LE(std::abs(shipped - calibrated), 2e-3f * std::max(1.0f, std::abs(shipped)))
      << what << ": shipped " << shipped << ", calibration gives " << calibrated
      << " (re-run scripts/calibrate-rig)";
}

void ExpectNear(const Vec3f& shipped, const Vec3f& calibrated, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    ExpectNear(shipped[i], calibrated[i], what + "[" + std::to_string(i) + "]");
}

void ExpectSameConfigs(const std::vector<std::pair<std::string, ParamConfig>>& shipped,
                       const std::vector<std::pair<std::string, ParamConfig>>& calibrated,
                       const std::string& table) {
  ASSERT_EQ(shipped.size(), calibrated.size()) << table;
  for (size_t i = 0; i < shipped.size(); ++i) {
    ASSERT_EQ(shipped[i].first, calibrated[i].first) << table;
    const std::string& name = shipped[i].first;
    // A rig file's recipe is an object: its order is not kept.
    ParamConfig config = shipped[i].second, other = calibrated[i].second;
    std::sort(config.begin(), config.end());
    std::sort(other.begin(), other.end());
    ASSERT_EQ(config.size(), other.size()) << table << "." << name;
    for (size_t j = 0; j < config.size(); ++j) {
      EXPECT_EQ(config[j].first, other[j].first) << table << "." << name;
      ExpectNear(config[j].second, other[j].second, table + "." + name + "." + config[j].first);
    }
  }
}

TEST(RigCalibrationTest, ShippedRigIsTheCalibration) {
  const RigSpec seed = ReadRigSpec(kData / "rigs" / "ict_seed.json");
  const RigSpec shipped = ReadRigSpec(kData / "rigs" / "ict_default.json");
  const CalibratedRig result = CalibrateRig(seed, test::BuiltinHead(), Examples());
  ASSERT_EQ(shipped.muscles.size(), result.spec.muscles.size());
  for (size_t m = 0; m < shipped.muscles.size(); ++m) {
    const MuscleSpec &a = shipped.muscles[m], &b = result.spec.muscles[m];
    const std::string what = "muscle '" + a.name + "'";
    EXPECT_EQ(a.name, b.name);
    ASSERT_STREQ(a.type(), b.type()) << what;
    // Every number the calibration fits, as the muscle's kind lays them out.
    const MuscleFitLayout x = FitLayout(a.kind, 0.0f), y = FitLayout(b.kind, 0.0f);
    ASSERT_EQ(x.values.size(), y.values.size()) << what;
    for (size_t i = 0; i < x.values.size(); ++i) {
      ExpectNear(static_cast<float>(x.values[i]), static_cast<float>(y.values[i]),
                 what + ": fitted value " + std::to_string(i));
    }
  }
  ExpectNear(shipped.jaw.pivot_left.offset, result.spec.jaw.pivot_left.offset, "jaw: pivot_left");
  ExpectNear(shipped.jaw.max_open_deg, result.spec.jaw.max_open_deg, "jaw: max_open_deg");
  ExpectNear(shipped.jaw.max_forward, result.spec.jaw.max_forward, "jaw: max_forward");
  ExpectNear(shipped.jaw.max_side, result.spec.jaw.max_side, "jaw: max_side");
  ExpectSameConfigs(shipped.arkit, result.spec.arkit, "arkit");
  ExpectSameConfigs(shipped.action_units, result.spec.action_units, "action_units");
  ExpectSameConfigs(shipped.visemes, result.spec.visemes, "visemes");

  // Every fitted shape comes closer to its measurement, and the fit converged.
  EXPECT_EQ(result.summary.termination, "CONVERGENCE");
  EXPECT_LT(result.summary.final_cost, 0.6 * result.summary.initial_cost);
  for (const ShapeReport& shape : result.summary.shapes) {
    if (!shape.fitted) continue;
    EXPECT_LT(shape.after.rms_error_mm, shape.before.rms_error_mm) << shape.label;
    EXPECT_GT(shape.after.cosine, shape.before.cosine) << shape.label;
  }
}

TEST(RigCalibrationTest, LeftAndRightStayMirrorImages) {
  const RigSpec& spec = test::DefaultRig().spec();
  int pairs = 0;
  for (const MuscleSpec& muscle : spec.muscles) {
    if (muscle.name.find("left") == std::string::npos) continue;
    const std::string twin = MirrorName(muscle.name);
    const auto it = std::find_if(spec.muscles.begin(), spec.muscles.end(),
                                 [&](const MuscleSpec& m) { return m.name == twin; });
    ASSERT_NE(it, spec.muscles.end()) << twin;
    EXPECT_TRUE(*it == Mirror(muscle)) << muscle.name;
    ++pairs;
  }
  EXPECT_GE(pairs, 10);
  // Midline muscles keep their points on the midline.
  for (const MuscleSpec& muscle : spec.muscles) {
    if (!MirrorName(muscle.name).empty()) continue;
    const MuscleFitLayout layout = FitLayout(muscle.kind, 0.0f);
    for (int i = 0; i < layout.point_values; i += 3)
      EXPECT_EQ(layout.values[i], 0.0) << muscle.name << ": point " << i / 3;
  }
}

// Passive tissue that muscles drive (MuscleSpec::driven_by) is fitted through its drivers: a
// malar sheet over the cheek that the orbicularis oculi pushes, fitted to cheekRaiser alone,
// takes a geometry of its own, stays out of the recipe, and brings the shape closer than the
// same fit without it.
TEST(RigCalibrationTest, DrivenTissueIsFittedThroughItsDrivers) {
  const RigSpec seed = ReadRigSpec(kData / "rigs" / "ict_seed.json");
  RigSpec with = seed;
  MuscleSpec malar;
  malar.name = "malar_sheet_left";
  SheetMuscleSpec sheet;
  sheet.bone = {"left_eye_outer_corner", Vec3f(0.0f, -0.15f, 0.0f)};
  sheet.skin = {"jaw_left_3", Vec3f(-0.17f, 0.16f, 0.23f)};
  sheet.semi_a = 0.4f, sheet.semi_b = 0.56f, sheet.max_pull = 0.08f, sheet.bulge = 0.02f;
  malar.kind = sheet;
  malar.driven_by = {{"orbicularis_oculi_left", 1.0f}};
  with.muscles.push_back(malar);
  with.muscles.push_back(Mirror(malar));
  std::vector<ExampleShape> cheek;
  for (const ExampleShape& e : Examples())
    if (e.label == "cheekRaiser_L") cheek.push_back(e);
  ASSERT_EQ(cheek.size(), 1u);
  RigCalibrationOptions options;
  options.max_iterations = 8;
  options.threads = 2;
  const CalibratedRig plain = CalibrateRig(seed, test::BuiltinHead(), cheek, options);
  const CalibratedRig driven = CalibrateRig(with, test::BuiltinHead(), cheek, options);
  const ShapeComparison& a = plain.summary.shapes[0].after;
  const ShapeComparison& b = driven.summary.shapes[0].after;
  std::printf("cheekRaiser_L without the malar sheet: cosine %.3f rms %.2f mm; with: %.3f %.2f\n",
              a.cosine, a.rms_error_mm, b.cosine, b.rms_error_mm);
  EXPECT_GT(b.cosine, a.cosine + 0.1);
  EXPECT_LT(b.rms_error_mm, a.rms_error_mm);
  const auto fitted =
      std::find_if(driven.spec.muscles.begin(), driven.spec.muscles.end(),
                   [](const MuscleSpec& m) { return m.name == "malar_sheet_left"; });
  ASSERT_NE(fitted, driven.spec.muscles.end());
  EXPECT_FALSE(*fitted == malar) << "its geometry is fitted";
  EXPECT_EQ(fitted->driven_by, malar.driven_by);
  for (const auto& [label, recipe] : driven.spec.arkit)
    for (const auto& [name, value] : recipe) EXPECT_EQ(name.find("malar"), std::string::npos);
}

TEST(RigCalibrationTest, LabelsFindTheirRecipes) {
  const RigSpec& spec = test::DefaultRig().spec();
  ASSERT_TRUE(LabelRecipe(spec, "mouthSmile_L").has_value());
  EXPECT_EQ(*LabelRecipe(spec, "mouthSmile_L"), *LabelRecipe(spec, "mouthSmileLeft"));
  // One side of an unsided shape: that side's muscles only.
  const ParamConfig left = *LabelRecipe(spec, "browInnerUp_L");
  ASSERT_FALSE(left.empty());
  for (const auto& [name, value] : left) EXPECT_EQ(name.find("right"), std::string::npos) << name;
  EXPECT_TRUE(LabelRecipe(spec, "cheekRaiser_R").has_value());  // AU6's right side
  EXPECT_TRUE(LabelRecipe(spec, "AU12").has_value());
  EXPECT_FALSE(LabelRecipe(spec, "PupilDilate_L").has_value());
  EXPECT_EQ(ArkitLabel("mouthSmile_R"), "mouthSmileRight");
  EXPECT_EQ(ArkitLabel("jawOpen"), "jawOpen");
}

}  // namespace
}  // namespace facies
