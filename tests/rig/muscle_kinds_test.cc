// The closed list of muscle kinds (muscle_models.h): type names, dispatch, mirror images and the
// calibration's layout of each kind.
#include <gtest/gtest.h>

#include <variant>

#include "facies/rig/muscle_models.h"
#include "facies/rig/muscles/lee.h"
#include "facies/rig/muscles/linear.h"
#include "facies/rig/muscles/muscle_kind.h"
#include "facies/rig/muscles/roll.h"
#include "facies/rig/muscles/sheet.h"
#include "facies/rig/muscles/sphincter.h"
#include "facies/rig/rig_point.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

TEST(MuscleKindsTest, TypeNamesFollowTheVariant) {
  EXPECT_EQ(MuscleTypeNames(), "linear, sphincter, sheet, roll");
  for (const char* name : {"linear", "sphincter", "sheet", "roll"}) {
    const std::optional<MuscleKind> kind = MuscleKindOfType(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_STREQ(MuscleTypeName(*kind), name);
  }
  EXPECT_TRUE(std::holds_alternative<SheetMuscleSpec>(*MuscleKindOfType("sheet")));
  EXPECT_FALSE(MuscleKindOfType("spiral").has_value());
  EXPECT_FALSE(MuscleKindOfType("").has_value());
}

// One mesh with three landmarks to place muscles on: a 10 x 10 square (face scale 10).
Mesh Board() {
  Mesh mesh;
  mesh.positions.resize(3, 3);
  mesh.positions << 0, 0, 0, 10, 0, 0, 0, 10, 0;
  mesh.landmarks = {{"origin", 0}, {"left_point", 1}, {"up", 2}};
  return mesh;
}

TEST(MuscleKindsTest, DispatchGivesEachKindsOwnFormula) {
  const Mesh board = Board();
  const MuscleFrame frame{&board, 10.0f, LinearModel::kWaters};
  const Vec3f p(5, 1, 0), n = Vec3f::UnitZ();

  LinearMuscleSpec linear;
  linear.bone = {"origin", Vec3f::Zero()};
  linear.skin = {"left_point", Vec3f::Zero()};
  linear.max_pull = 0.1f;
  const PlacedMuscle waters = PlaceMuscle(linear, frame, "m");
  ASSERT_TRUE(std::holds_alternative<LinearMuscle>(waters.kind));
  const LinearMuscle& placed = std::get<LinearMuscle>(waters.kind);
  EXPECT_FLOAT_EQ(placed.pull, 1.0f);          // 0.1 face scales
  EXPECT_FLOAT_EQ(placed.geometry.rf, 14.0f);  // 1.4 muscle lengths
  EXPECT_EQ(MuscleDisplacement(waters, p, n, 0.5f),
            WatersLinearDisplacement(placed.geometry, p, 0.5f, 1.0f));
  EXPECT_EQ(MuscleOutline(waters).size(), 25u);

  // The same spec in a Lee rig is a Lee muscle.
  const MuscleFrame lee_frame{&board, 10.0f, LinearModel::kLee};
  const PlacedMuscle lee = PlaceMuscle(linear, lee_frame, "m");
  ASSERT_TRUE(std::holds_alternative<LeeMuscle>(lee.kind));
  EXPECT_EQ(MuscleDisplacement(lee, p, n, 0.5f),
            LeeDisplacement(Vec3f::Zero(), Vec3f(10, 0, 0), p, 1.0f, 1.0f, 1.0f, 0.5f));

  SphincterMuscleSpec ring;
  ring.centre = {"origin", Vec3f(0.5f, 0, 0)};
  ring.semi_a = ring.semi_b = 0.5f;
  const PlacedMuscle sphincter = PlaceMuscle(ring, frame, "ring");
  const SphincterGeometry& g = std::get<SphincterMuscle>(sphincter.kind).geometry;
  EXPECT_EQ(g.centre, Vec3f(5, 0, 0));
  EXPECT_EQ(MuscleDisplacement(sphincter, p, n, 1.0f),
            WatersSphincterDisplacement(g, p, 1.0f, 0.3f, 0.0f));
  EXPECT_EQ(MuscleOutline(sphincter).size(), 26u);

  RollMuscleSpec roll;
  roll.centre = ring.centre;
  roll.roll_deg = 20.0f;
  const PlacedMuscle rolled = PlaceMuscle(roll, frame, "roll");
  EXPECT_EQ(MuscleDisplacement(rolled, p, n, 1.0f),
            RollDisplacement(std::get<RollMuscle>(rolled.kind).geometry, p, 1.0f,
                             20.0f * static_cast<float>(M_PI / 180.0)));

  SheetMuscleSpec sheet;
  sheet.skin = {"origin", Vec3f(0.5f, 0, 0)};
  sheet.bone = {"up", Vec3f::Zero()};
  const PlacedMuscle pulled = PlaceMuscle(sheet, frame, "sheet");
  EXPECT_EQ(MuscleDisplacement(pulled, p, n, 1.0f),
            WatersSheetDisplacement(std::get<SheetMuscle>(pulled.kind).geometry, p, 1.0f, 0.5f));

  // Every kind names the muscle and field of a bad point.
  ring.centre.landmark = "third_eye";
  EXPECT_EQ(test::ErrorOf([&] { PlaceMuscle(ring, frame, "muscle 'ring'"); }),
            "muscle 'ring': centre: unknown landmark 'third_eye'");
  linear.skin = linear.bone;
  EXPECT_EQ(test::ErrorOf([&] { PlaceMuscle(linear, frame, "muscle 'm'"); }),
            "muscle 'm': skin: the muscle has zero length");
}

TEST(MuscleKindsTest, MirrorImagesFlipXAndSwapSides) {
  SphincterMuscleSpec ring;
  ring.centre = {"left_mouth_corner", Vec3f(0.1f, 0.2f, 0.3f)};
  ring.axis_u = Vec3f(1, 0.5f, 0.25f);
  ring.axis_v = Vec3f(0.5f, 1, 0);
  const SphincterMuscleSpec mirrored = std::get<SphincterMuscleSpec>(Mirror(MuscleKind(ring)));
  EXPECT_EQ(mirrored.centre.landmark, "right_mouth_corner");
  EXPECT_EQ(mirrored.centre.offset, Vec3f(-0.1f, 0.2f, 0.3f));
  // u x v still points the same way out of the face after the flip.
  EXPECT_GT(mirrored.axis_u.cross(mirrored.axis_v).z() * ring.axis_u.cross(ring.axis_v).z(), 0);
  EXPECT_TRUE(std::get<SphincterMuscleSpec>(Mirror(MuscleKind(mirrored))) == ring);

  LinearMuscleSpec linear;
  linear.bone = {"jaw_left_1", Vec3f(-0.1f, 0, 0)};
  linear.skin = {"chin", Vec3f::Zero()};
  const LinearMuscleSpec twin = std::get<LinearMuscleSpec>(Mirror(MuscleKind(linear)));
  EXPECT_EQ(twin.bone, (RigPoint{"jaw_right_1", Vec3f(0.1f, 0, 0)}));
  EXPECT_EQ(twin.skin, linear.skin);  // on the midline
}

// The calibration reads each kind's numbers and writes them back: the round trip is exact, the
// bounds hold the seed, and the points come first.
TEST(MuscleKindsTest, FitLayoutRoundTripsEveryKind) {
  LinearMuscleSpec linear;
  linear.bone.offset = Vec3f(0.1f, 0.2f, 0.3f);
  linear.rs = 0.9f;
  linear.rf = 1.25f;
  SphincterMuscleSpec sphincter;
  sphincter.centre.offset = Vec3f(0, -0.01f, 0.02f);
  SheetMuscleSpec sheet;
  sheet.max_pull = 0.07f;
  RollMuscleSpec roll;
  roll.roll_deg = -12.0f;
  for (const MuscleKind& kind :
       {MuscleKind(linear), MuscleKind(sphincter), MuscleKind(sheet), MuscleKind(roll)}) {
    const MuscleFitLayout layout = FitLayout(kind, 0.05f);
    const char* type = MuscleTypeName(kind);
    ASSERT_EQ(layout.lower.size(), layout.values.size()) << type;
    ASSERT_EQ(layout.upper.size(), layout.values.size()) << type;
    EXPECT_EQ(layout.point_values % 3, 0) << type;
    EXPECT_GE(layout.point_values, 3) << type;
    for (size_t i = 0; i < layout.values.size(); ++i) {
      EXPECT_LE(layout.lower[i], layout.values[i]) << type << " " << i;
      EXPECT_GE(layout.upper[i], layout.values[i]) << type << " " << i;
    }
    for (int i = 0; i < 3; ++i)  // the first point travels as far as the calibration lets it
      EXPECT_NEAR(layout.upper[i] - layout.values[i], 0.05, 1e-9) << type << " " << i;
    EXPECT_TRUE(FromFitValues(kind, layout.values.data()) == kind) << type;
  }
  // The linear layout keeps rf as rf - rs, so bounds on the width keep rf > rs.
  const MuscleFitLayout l = FitLayout(MuscleKind(linear), 0.05f);
  EXPECT_FLOAT_EQ(static_cast<float>(l.values[8]), 0.35f);
  EXPECT_GT(l.lower[8], 0.0);
}

}  // namespace
}  // namespace facies
