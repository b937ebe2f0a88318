// What the calibrated default rig's expressions do, measured on the face: the ARKit shapes
// against the kit's measured ones, the emotions and the visemes by their geometric criteria
// (docs/expressions.md has the tables and the targets not reached yet).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "facies/calibrate/rig_calibration.h"
#include "facies/rig/expressions.h"
#include "support/default_rig.h"

namespace facies {
namespace {

constexpr float kMm = 10.0f;  // the built-in head is in centimetres

const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

Vec3f At(const Positions& positions, const Rig& rig, const char* landmark) {
  return positions.row(rig.rest().GetLandmark(landmark).vertex);
}

// The face's measures (mm) that the criteria speak of, in a pose.
struct FaceMeasures {
  float corner_y = 0;        // mean height of the two lip corners
  float mouth_width = 0;     // corner to corner
  float lip_front_z = 0;     // mean forwardness of the outer lip centres
  float inner_gap = 0;       // mean vertical gap of the inner-lip pairs 61-67, 62-66, 63-65
  float brow_y = 0;          // mean height of the ten brow points
  float inner_brow_y = 0;    // mean height of the two inner brow ends
  float inner_brow_gap = 0;  // between the inner brow ends
  float eye_aperture = 0;    // mean upper-to-lower lid distance of both eyes
  float upper_lip_y = 0;     // height of the upper lip's outer centre
  float ala_y = 0;           // mean height of the nose wings
  float chin_y = 0;
  float sclera_above_iris = 0;  // mean height of the upper lids' middle above the irises' tops
};

FaceMeasures Measure(const Rig& rig, const Positions& p) {
  FaceMeasures m;
  auto at = [&](const char* name) { return At(p, rig, name); };
  m.corner_y = kMm * 0.5f * (at("left_mouth_corner").y() + at("right_mouth_corner").y());
  m.mouth_width = kMm * (at("left_mouth_corner") - at("right_mouth_corner")).norm();
  m.lip_front_z =
      kMm * 0.5f * (at("upper_lip_outer_center").z() + at("lower_lip_outer_center").z());
  m.inner_gap = kMm / 3 *
                ((at("upper_lip_inner_left").y() - at("lower_lip_inner_left").y()) +
                 (at("upper_lip_inner_center").y() - at("lower_lip_inner_center").y()) +
                 (at("upper_lip_inner_right").y() - at("lower_lip_inner_right").y()));
  for (const char* side : {"left", "right"}) {
    for (const char* point : {"_brow_inner", "_brow_3", "_brow_center", "_brow_1", "_brow_outer"})
      m.brow_y += kMm / 10 * at((std::string(side) + point).c_str()).y();
    m.inner_brow_y += kMm / 2 * at((std::string(side) + "_brow_inner").c_str()).y();
    const std::string eye = std::string(side) + "_eye_";
    m.eye_aperture +=
        kMm / 4 *
        ((at((eye + "upper_inner").c_str()) - at((eye + "lower_inner").c_str())).norm() +
         (at((eye + "upper_outer").c_str()) - at((eye + "lower_outer").c_str())).norm());
    // The top of the iris as it shows: the highest posed vertex of the iris' front cap (within
    // 28 degrees of the eye's forward axis, as the renderer colours it).
    const std::vector<int32_t>& sclera = rig.rest().GetPart(std::string("sclera_") + side).vertices;
    Vec3f centre = Vec3f::Zero();
    for (int32_t v : sclera) centre += Vec3f(p.row(v));
    centre /= static_cast<float>(sclera.size());
    Vec3f forward = Vec3f::Zero();  // the eye's axis: toward the mean of the iris' vertices
    const std::vector<int32_t>& iris = rig.rest().GetPart(std::string("iris_") + side).vertices;
    for (int32_t v : iris) forward += (Vec3f(p.row(v)) - centre).normalized();
    forward.normalize();
    float iris_top = -1e9f;
    for (int32_t v : iris) {
      if ((Vec3f(p.row(v)) - centre).normalized().dot(forward) >
          std::cos(28.0f * 3.14159265f / 180))
        iris_top = std::max(iris_top, p(v, 1));
    }
    const float lid =
        0.5f * (at((eye + "upper_inner").c_str()).y() + at((eye + "upper_outer").c_str()).y());
    m.sclera_above_iris += kMm / 2 * (lid - iris_top);
  }
  m.inner_brow_gap = kMm * (at("left_brow_inner") - at("right_brow_inner")).norm();
  m.upper_lip_y = kMm * at("upper_lip_outer_center").y();
  m.ala_y = kMm * 0.5f * (at("nose_left_ala").y() + at("nose_right_ala").y());
  m.chin_y = kMm * at("chin").y();
  return m;
}

Positions PoseOf(const Rig& rig, const RigParams& params) {
  Positions p;
  rig.Deform(params, &p);
  return p;
}

FaceMeasures Rest(const Rig& rig) { return Measure(rig, rig.rest().positions); }

FaceMeasures Emotion(const Rig& rig, Emotion emotion) {
  ExpressionBuilder builder(rig);
  builder.AddEmotion(emotion, 1.0f);
  return Measure(rig, PoseOf(rig, builder.Finish()));
}

TEST(ExpressionTargetsTest, ArkitShapesAgainstTheMeasuredOnes) {
  const Rig& rig = test::DefaultRig();
  const std::vector<ExampleShape> examples =
      ReadExampleShapes(kData / "ict-facekit" / "expression_shapes.json", rig.rest());
  const std::vector<ShapeReport> reports =
      CompareWithExamples(rig, examples, FaceShapeArea(rig.rest()));
  // The shapes that meet every target today (cosine >= 0.9, magnitude 0.8-1.25x, every
  // landmark moved > 2 mm within max(1.5 mm, 20%), normal sign on >= 80%); the others are in
  // docs/expressions.md with their measurements.
  const std::set<std::string> passing = {"eyeLookUp_L", "eyeLookUp_R", "mouthFrown_L",
                                         "mouthFrown_R"};
  for (const ShapeReport& r : reports) {
    if (!r.modelled) continue;
    const ShapeComparison& c = r.before;
    std::printf("%-18s cos %.2f mag %.2f landmarks %d/%d normal %.0f%% %s\n", r.label.c_str(),
                c.cosine, c.magnitude, c.landmarks_within, c.landmarks_moved,
                100 * c.normal_agreement, c.Passes() ? "PASS" : "");
    if (passing.count(r.label)) {
      EXPECT_TRUE(c.Passes()) << r.label;
    }
    // Every modelled shape at least points the measured way.
    if (r.label.rfind("eyeLookIn", 0) != 0 && r.label.rfind("eyeLookOut", 0) != 0 &&
        r.label != "mouthClose") {
      EXPECT_GT(c.cosine, 0.45) << r.label;
    }
  }
}

TEST(ExpressionTargetsTest, EmotionsMeetTheirGeometricCriteria) {
  const Rig& rig = test::DefaultRig();
  const FaceMeasures rest = Rest(rig);
  const FaceMeasures happy = Emotion(rig, Emotion::kHappiness);
  const FaceMeasures surprise = Emotion(rig, Emotion::kSurprise);
  const FaceMeasures sad = Emotion(rig, Emotion::kSadness);
  const FaceMeasures anger = Emotion(rig, Emotion::kAnger);
  const FaceMeasures disgust = Emotion(rig, Emotion::kDisgust);
  const FaceMeasures fear = Emotion(rig, Emotion::kFear);
  std::printf("happiness: corners +%.1f mm, eyes %.1f -> %.1f mm\n", happy.corner_y - rest.corner_y,
              rest.eye_aperture, happy.eye_aperture);
  std::printf("surprise: brows +%.1f mm, sclera above iris %.1f mm (rest %.1f)\n",
              surprise.brow_y - rest.brow_y, surprise.sclera_above_iris, rest.sclera_above_iris);
  std::printf("sadness: inner brows +%.1f mm, corners %.1f mm\n",
              sad.inner_brow_y - rest.inner_brow_y, sad.corner_y - rest.corner_y);
  std::printf("anger: brows %.1f mm, inner brow gap %.1f mm, lip gap %.2f mm (rest %.2f)\n",
              anger.brow_y - rest.brow_y, anger.inner_brow_gap - rest.inner_brow_gap,
              anger.inner_gap, rest.inner_gap);
  std::printf("disgust: upper lip +%.1f mm, nose wings +%.1f mm\n",
              disgust.upper_lip_y - rest.upper_lip_y, disgust.ala_y - rest.ala_y);
  std::printf(
      "fear: brows +%.1f mm, inner brow gap %.1f mm, upper lids +%.1f mm, mouth width "
      "%+.1f mm\n",
      fear.brow_y - rest.brow_y, fear.inner_brow_gap - rest.inner_brow_gap,
      fear.sclera_above_iris - rest.sclera_above_iris, fear.mouth_width - rest.mouth_width);
  // Happiness (a Duchenne smile): the lip corners up >= 8 mm, the eyes narrowed.
  EXPECT_GE(happy.corner_y - rest.corner_y, 8.0f);
  EXPECT_LT(happy.eye_aperture, rest.eye_aperture);
  // Surprise: the brows up >= 8 mm, sclera above the irises (at rest the lids cover their tops).
  EXPECT_GE(surprise.brow_y - rest.brow_y, 8.0f);
  EXPECT_GT(surprise.sclera_above_iris, 0.0f);
  EXPECT_LT(rest.sclera_above_iris, 0.0f);
  // Sadness: the inner brows up, the lip corners down.
  EXPECT_GT(sad.inner_brow_y - rest.inner_brow_y, 3.0f);
  EXPECT_LT(sad.corner_y - rest.corner_y, -3.0f);
  // Anger: the brows down and together, the lips pressed.
  EXPECT_LT(anger.brow_y - rest.brow_y, -1.5f);
  EXPECT_LT(anger.inner_brow_gap - rest.inner_brow_gap, -1.0f);
  EXPECT_LE(anger.inner_gap, rest.inner_gap);
  // Disgust: the upper lip up, the nose wrinkled (its wings up).
  EXPECT_GT(disgust.upper_lip_y - rest.upper_lip_y, 2.0f);
  EXPECT_GT(disgust.ala_y - rest.ala_y, 3.0f);
  // Fear: the brows up and together, the upper lids raised, the lips stretched.
  EXPECT_GT(fear.brow_y - rest.brow_y, 4.0f);
  EXPECT_LT(fear.inner_brow_gap - rest.inner_brow_gap, -0.3f);  // -0.46 mm: together, but little
  EXPECT_GT(fear.sclera_above_iris - rest.sclera_above_iris, 1.5f);
  EXPECT_GT(fear.mouth_width - rest.mouth_width, 5.0f);
}

TEST(ExpressionTargetsTest, PuckerAndFunnelFromTheirDescriptions) {
  // No measured example: built from ARKit's descriptions on the calibrated muscles.
  const Rig& rig = test::DefaultRig();
  const FaceMeasures rest = Rest(rig);
  ExpressionBuilder pucker_builder(rig);
  pucker_builder.AddArkit("mouthPucker", 1.0f);
  const FaceMeasures pucker = Measure(rig, PoseOf(rig, pucker_builder.Finish()));
  EXPECT_GE(pucker.lip_front_z - rest.lip_front_z, 8.0f);   // protruded >= 8 mm
  EXPECT_LE(pucker.mouth_width, 0.75f * rest.mouth_width);  // narrowed >= 25%
  EXPECT_LE(pucker.inner_gap, rest.inner_gap + 0.5f);       // closed
  ExpressionBuilder funnel_builder(rig);
  funnel_builder.AddArkit("mouthFunnel", 1.0f);
  const FaceMeasures funnel = Measure(rig, PoseOf(rig, funnel_builder.Finish()));
  EXPECT_GT(funnel.lip_front_z - rest.lip_front_z, 3.0f);   // forward,
  EXPECT_LT(funnel.mouth_width, 0.92f * rest.mouth_width);  // rounded
  EXPECT_GT(funnel.inner_gap, 5.0f);                        // and open
}

TEST(ExpressionTargetsTest, VisemesMeetTheirGeometricCriteria) {
  const Rig& rig = test::DefaultRig();
  const FaceMeasures rest = Rest(rig);
  std::vector<Positions> poses;
  for (const std::string& name : VisemeNames()) {
    ExpressionBuilder builder(rig);
    builder.AddViseme(name, 1.0f);
    poses.push_back(PoseOf(rig, builder.Finish()));
    const FaceMeasures m = Measure(rig, poses.back());
    std::printf("%-3s width %+5.1f%%  protrusion %+5.1f mm  lip gap %5.2f mm  chin %+5.1f mm\n",
                name.c_str(), 100 * (m.mouth_width / rest.mouth_width - 1),
                m.lip_front_z - rest.lip_front_z, m.inner_gap, m.chin_y - rest.chin_y);
    if (name == "ou" || name == "oh") {  // rounded and protruded
      EXPECT_LE(m.mouth_width, 0.75f * rest.mouth_width) << name;
      EXPECT_GE(m.lip_front_z - rest.lip_front_z, 6.0f) << name;
    }
    if (name == "aa") {
      EXPECT_LE(m.chin_y - rest.chin_y, -15.0f);  // the jaw open >= 1.5 cm
    }
    if (name == "PP") {
      EXPECT_LE(m.inner_gap, rest.inner_gap);  // sealed
    }
    if (name == "FF") {
      // The lower lip tucked under the upper incisors: its inner edge at their cutting edge.
      const std::vector<int32_t>& teeth = rig.rest().GetPart("upper_teeth").vertices;
      float front = -1e9f, edge = 1e9f;
      for (int32_t v : teeth) front = std::max(front, poses.back()(v, 2));
      for (int32_t v : teeth) {
        if (poses.back()(v, 2) > front - 0.3f) edge = std::min(edge, poses.back()(v, 1));
      }
      const Vec3f lip = At(poses.back(), rig, "lower_lip_inner_center");
      std::printf("FF: the lower lip's inner edge %+.1f mm above, %+.1f mm before the incisors\n",
                  kMm * (lip.y() - edge), kMm * (lip.z() - front));
      EXPECT_LT(std::abs(kMm * (lip.y() - edge)), 2.5f);
      EXPECT_GT(kMm * (lip.z() - front), -3.0f);
      EXPECT_LT(kMm * (lip.z() - front), 1.0f);
    }
  }
  // Every pair of the 15 differs by at least 2 mm somewhere on the lips (or is reported).
  std::vector<int32_t> lips;
  for (int v = 0; v < rig.rest().NumVertices(); ++v) {
    for (int landmark = 48; landmark < 68; ++landmark) {
      if ((rig.rest().positions.row(v) -
           rig.rest().positions.row(rig.rest().landmarks[landmark].vertex))
              .norm() < 0.3f) {
        lips.push_back(v);
        break;
      }
    }
  }
  int alike = 0;
  for (size_t a = 0; a < poses.size(); ++a) {
    for (size_t b = a + 1; b < poses.size(); ++b) {
      float most = 0;
      for (int32_t v : lips)
        most = std::max(most, kMm * (poses[a].row(v) - poses[b].row(v)).norm());
      if (most < 2.0f) {
        std::printf("alike: %s %s (%.1f mm)\n", VisemeNames()[a].c_str(), VisemeNames()[b].c_str(),
                    most);
        ++alike;
      }
    }
  }
  std::printf("%d of 105 viseme pairs differ by less than 2 mm on the lips\n", alike);
  EXPECT_EQ(alike, 0);
}

}  // namespace
}  // namespace facies
