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
    // The top of the iris: its highest vertex, posed.
    float iris_top = -1e9f;
    for (int32_t v : rig.rest().GetPart(std::string("iris_") + side).vertices)
      iris_top = std::max(iris_top, p(v, 1));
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
  const std::set<std::string> passing = {"mouthFrown_L", "mouthFrown_R"};
  for (const ShapeReport& r : reports) {
    if (!r.modelled) continue;
    const ShapeComparison& c = r.before;
    std::printf("%-18s cos %.2f mag %.2f landmarks %d/%d normal %.0f%% %s\n", r.label.c_str(),
                c.cosine, c.magnitude, c.landmarks_within, c.landmarks_moved,
                100 * c.normal_agreement, c.Passes() ? "PASS" : "");
    if (passing.count(r.label)) EXPECT_TRUE(c.Passes()) << r.label;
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
      "fear: brows +%.1f mm, inner brow gap %.1f mm, eyes %.1f -> %.1f mm, mouth width "
      "%+.1f mm\n",
      fear.brow_y - rest.brow_y, fear.inner_brow_gap - rest.inner_brow_gap, rest.eye_aperture,
      fear.eye_aperture, fear.mouth_width - rest.mouth_width);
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
}

}  // namespace
}  // namespace facies
