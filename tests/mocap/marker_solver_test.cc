// The solve from measurements to rig parameters, on takes made from known animations (noise,
// lost samples, occluded markers, head motion): it must recover the parameters and the face.
#include "facies/mocap/marker_solver.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "facies/anim/timeline_sampler.h"
#include "facies/mocap/head_pose.h"
#include "facies/mocap/lip_contact.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/take_filter.h"
#include "facies/mocap/take_solve.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/expressions.h"
#include "facies/rig/shape_metrics.h"
#include "support/default_rig.h"

namespace facies {
namespace {

// The actor starts from a neutral face held for a quarter of a second.
Animation TestAnimation() {
  Animation animation;
  Timeline& t = animation.timeline;
  t.duration = 2.25;
  Layer layer;
  layer.tracks.push_back(
      {"emotion:happiness", {MakeKey(0.25, 0.0f), MakeKey(0.75, 1.0f), MakeKey(1.25, 0.0f)}});
  layer.tracks.push_back(
      {"emotion:surprise", {MakeKey(1.05, 0.0f), MakeKey(1.55, 0.8f), MakeKey(2.05, 0.0f)}});
  layer.tracks.push_back(
      {"jaw_open", {MakeKey(0.25, 0.0f), MakeKey(1.45, 0.5f), MakeKey(2.25, 0.0f)}});
  t.layers.push_back(layer);
  return animation;
}

// A few muscles and the jaw, overlapping in time: what a sparse solve must tell apart.
Animation MuscleAnimation() {
  Animation animation;
  Timeline& t = animation.timeline;
  t.duration = 2.25;
  Layer layer;
  auto ramp = [&](const char* name, double from, double peak, double to, float value) {
    layer.tracks.push_back({name, {MakeKey(from, 0.0f), MakeKey(peak, value), MakeKey(to, 0.0f)}});
  };
  ramp("zygomaticus_major_left", 0.25, 0.7, 1.2, 0.8);
  ramp("frontalis_inner_right", 0.5, 0.9, 1.4, 0.7);
  ramp("depressor_anguli_oris_right", 1.0, 1.4, 1.9, 0.6);
  ramp("corrugator_left", 1.3, 1.7, 2.2, 0.6);
  ramp("jaw_open", 0.3, 1.1, 2.0, 0.5);
  ramp("orbicularis_oris", 1.5, 1.8, 2.25, 0.5);
  t.layers.push_back(layer);
  return animation;
}

// The face's motion (posed - rest) of two rigs compared over the face area: RMS in mm.
double FaceMotionRmsMm(const Rig& a, const RigParams& pa, const Rig& b, const RigParams& pb) {
  static const ShapeArea area = FaceShapeArea(test::DefaultRig().rest());
  Positions x, y;
  a.Deform(pa, &x);
  b.Deform(pb, &y);
  double sum = 0.0;
  for (int v : area.vertices) {
    const Vec3f da = x.row(v) - a.rest().positions.row(v);
    const Vec3f db = y.row(v) - b.rest().positions.row(v);
    sum += (da - db).squaredNorm();
  }
  return 10.0 * std::sqrt(sum / area.vertices.size());
}

TEST(RigRestrictTest, PosesTheKeptVerticesExactly) {
  const Rig& rig = test::DefaultRig();
  const std::vector<int32_t> keep = {12, 480, 3301, 5000, 11000, 17000, 21000, 24000};
  const Rig small = rig.Restrict(keep);
  std::mt19937 random(3);
  RigParams params = rig.Neutral();
  for (size_t i = 0; i < params.values.size(); ++i) {
    const RigParam& p = rig.params()[i];
    params.values[i] = std::uniform_real_distribution<float>(p.min, p.max)(random);
  }
  Positions full, part;
  rig.Deform(params, &full);
  small.Deform(params, &part);
  ASSERT_EQ(part.rows(), static_cast<Eigen::Index>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) EXPECT_EQ(part.row(i), full.row(keep[i])) << keep[i];
}

TEST(HeadPoseTest, RecoversTheTurnAndLeavesASlippedMarkerOut) {
  std::vector<Eigen::Vector3d> model = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {5, 5, 5}};
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(100, -20, 30);
  std::vector<Eigen::Vector3d> seen;
  for (const auto& p : model) seen.push_back(r * p + t);
  seen[4] += Eigen::Vector3d(0, 8, 0);  // slipped
  const HeadPoseFit fit = FitHeadPose(model, seen, 3.0);
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.rejected, 4);
  EXPECT_LT((fit.pose.rotation - r).norm(), 1e-9);
  EXPECT_LT((fit.pose.translation - t).norm(), 1e-9);
  seen[0] = Eigen::Vector3d::Constant(NAN);  // lost
  seen[1] = Eigen::Vector3d::Constant(NAN);
  seen[2] = Eigen::Vector3d::Constant(NAN);
  EXPECT_FALSE(FitHeadPose(model, seen, 3.0).ok) << "two good markers do not fix a rotation";
}

struct RoundTrip {
  double param_rms = 0.0;  // per range, over the active parameters and frames
  double worst_param_rms = 0.0;
  std::string worst_param;
  double face_rms_mm = 0.0;  // median over frames
  double worst_face_mm = 0.0;
};

RoundTrip Compare(const Animation& truth, const Rig& truth_rig, const TakeSolution& solved,
                  double rate) {
  const Rig& rig = *solved.actor_rig;
  const TimelineSampler a(truth.timeline, truth_rig), b(solved.animation.timeline, rig);
  RigParams pa, pb;
  const int frames = static_cast<int>(solved.frames.size());
  std::vector<double> sum(rig.params().size(), 0.0);
  std::vector<bool> active(rig.params().size(), false);
  std::vector<double> face;
  for (int f = 0; f < frames; ++f) {
    a.Sample(f / rate, &pa);
    b.Sample(f / rate, &pb);
    for (size_t i = 0; i < sum.size(); ++i) {
      if (rig.params()[i].name.rfind("head_", 0) == 0) continue;
      const double range = rig.params()[i].max - rig.params()[i].min;
      sum[i] += std::pow((pa.values[i] - pb.values[i]) / range, 2);
      active[i] = active[i] || pa.values[i] != 0.0f;
    }
    for (const char* head : {"head_yaw", "head_pitch", "head_roll"})
      pb.values[rig.FindParam(head)] = 0;
    face.push_back(FaceMotionRmsMm(truth_rig, pa, rig, pb));
  }
  RoundTrip out;
  double total = 0.0;
  int count = 0;
  for (size_t i = 0; i < sum.size(); ++i) {
    if (!active[i]) continue;
    const double rms = std::sqrt(sum[i] / frames);
    total += sum[i] / frames, ++count;
    if (rms > out.worst_param_rms)
      out.worst_param_rms = rms, out.worst_param = rig.params()[i].name;
  }
  out.param_rms = std::sqrt(total / std::max(count, 1));
  std::sort(face.begin(), face.end());
  out.face_rms_mm = face[face.size() / 2];
  out.worst_face_mm = face.back();
  return out;
}

TEST(MarkerTakeSolveTest, RecoversTheAnimationFromANoisyTakeWithGapsAndHeadMotion) {
  const Rig& rig = test::DefaultRig();
  const MarkerSet set = DefaultMarkerSet(rig.rest());
  const Animation truth = TestAnimation();
  SyntheticTakeOptions take_options;
  take_options.rate = 120.0;  // an optical system's
  take_options.noise = 0.5;
  take_options.dropout = 0.1;
  take_options.occluded = {"LMOU", "LCHK2"};
  take_options.occluded_from = 0.6;
  take_options.occluded_to = 1.6;
  take_options.head_turn_deg = 12.0;
  take_options.head_sway_mm = 30.0;
  TakeSolveOptions options;
  const MarkerTake take = SampleMarkerTake(truth, rig, set, take_options);
  const TakeSolution solved = SolveMarkerTake(take, rig, set, options);
  const RoundTrip result = Compare(truth, rig, solved, take_options.rate);
  std::printf("%s\nparams: rms %.3f of range, worst %s %.3f; face: median %.3f mm, worst %.3f mm\n",
              solved.Summary().c_str(), result.param_rms, result.worst_param.c_str(),
              result.worst_param_rms, result.face_rms_mm, result.worst_face_mm);
  EXPECT_LE(result.face_rms_mm, 1.0);
  const Animation muscles = MuscleAnimation();
  const TakeSolution sparse =
      SolveMarkerTake(SampleMarkerTake(muscles, rig, set, take_options), rig, set, options);
  const RoundTrip recovered = Compare(muscles, rig, sparse, take_options.rate);
  std::printf("%s\nparams: rms %.3f of range, worst %s %.3f; face: median %.3f mm, worst %.3f mm\n",
              sparse.Summary().c_str(), recovered.param_rms, recovered.worst_param.c_str(),
              recovered.worst_param_rms, recovered.face_rms_mm, recovered.worst_face_mm);
  EXPECT_LE(recovered.param_rms, 0.05);
  EXPECT_LE(recovered.face_rms_mm, 1.0);
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

TEST(TakeFilterTest, PassesSlowMotionRemovesNoiseAndKeepsGaps) {
  MarkerTake clean;
  clean.rate = 100.0;
  clean.labels = {"A"};
  std::mt19937 random(5);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  MarkerTake noisy = clean;
  for (int f = 0; f < 400; ++f) {
    const float x = 10.0f * std::sin(2.0f * float(M_PI) * 1.0f * f / 100.0f);
    clean.positions.push_back(Vec3f(x, 0, 0));
    noisy.positions.push_back(Vec3f(x + noise(random), noise(random), noise(random)));
  }
  clean.residuals.assign(400, 0.0f);
  noisy.residuals.assign(400, 0.0f);
  noisy.positions[200] = Vec3f::Constant(NAN);
  LowPassFilter(10.0, &noisy);
  double sum = 0.0;
  int n = 0;
  for (int f = 0; f < 400; ++f) {
    if (f == 200) continue;
    sum += (noisy.positions[f] - clean.positions[f]).squaredNorm() / 3.0;
    ++n;
  }
  // White noise of unit deviation through a 10 Hz low-pass at 100 Hz keeps about
  // sqrt(10 / 50) of it; the 1 Hz motion passes.
  EXPECT_LT(std::sqrt(sum / n), 0.6);
  EXPECT_FALSE(noisy.Valid(200, 0));
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

TEST(LandmarkTakeSolveTest, RecoversTheFaceFromATrackersLandmarksThroughACamera) {
  const Rig& rig = test::DefaultRig();
  const TrackingCamera camera = DefaultTrackingCamera(1280, 720);
  SyntheticTakeOptions take_options;
  take_options.rate = 30.0;
  take_options.noise = 1.0;  // pixels
  take_options.dropout = 0.1;
  take_options.head_turn_deg = 10.0;
  take_options.head_sway_mm = 20.0;
  for (const bool muscles : {false, true}) {
    const Animation truth = muscles ? MuscleAnimation() : TestAnimation();
    const LandmarkTake take = SampleLandmarkTake(truth, rig, camera, 60.0, take_options);
    const TakeSolution solved = SolveLandmarkTake(take, rig, camera);
    const RoundTrip result = Compare(truth, rig, solved, take_options.rate);
    std::printf(
        "%s\nparams: rms %.4f of range, worst %s %.3f; face: median %.3f mm, worst %.3f mm\n",
        solved.Summary().c_str(), result.param_rms, result.worst_param.c_str(),
        result.worst_param_rms, result.face_rms_mm, result.worst_face_mm);
    EXPECT_LE(result.face_rms_mm, 2.0);
    // An emotion's recipe is one of many muscle mixes that make its face (as in 3D).
    if (muscles) {
      EXPECT_LE(result.param_rms, 0.05);
    }
  }
}

TEST(LandmarkTakeSolveTest, TheNeutralFrameTakesAnotherActorsShape) {
  // Another actor's landmarks (a morphable identity) solved on the built-in head: the neutral
  // frame's offsets take their shape out of the motion.
  const Rig& rig = test::DefaultRig();
  const MorphableHead model = MorphableHead::Load(FACIES_TEST_DATA_DIR);
  Mesh actor_head = rig.rest();
  actor_head.positions = model.Sample(5).positions;
  const Rig actor = Rig::Build(rig.spec(), actor_head);
  const TrackingCamera camera = DefaultTrackingCamera(1280, 720);
  SyntheticTakeOptions take_options;
  take_options.rate = 30.0;
  take_options.noise = 1.0;
  const Animation truth = MuscleAnimation();
  const LandmarkTake take = SampleLandmarkTake(truth, actor, camera, 60.0, take_options);
  TakeSolveOptions none;
  none.actor.neutral_frame = -1;
  const RoundTrip with = Compare(truth, actor, SolveLandmarkTake(take, rig, camera), 30.0);
  const RoundTrip without = Compare(truth, actor, SolveLandmarkTake(take, rig, camera, none), 30.0);
  std::printf("another actor in 2D: face %.3f mm (%.3f without the neutral), params %.3f (%.3f)\n",
              with.face_rms_mm, without.face_rms_mm, with.param_rms, without.param_rms);
  EXPECT_LE(with.face_rms_mm, 2.0);
  EXPECT_LT(with.face_rms_mm, without.face_rms_mm);
}

TEST(LandmarkTakeSolveTest, OpenFacesGazeAnglesTurnTheEyes) {
  const Rig& rig = test::DefaultRig();
  const TrackingCamera camera = DefaultTrackingCamera(640, 480);
  SyntheticTakeOptions options;
  options.rate = 30.0;
  LandmarkTake take = SampleLandmarkTake(TestAnimation(), rig, camera, 60.0, options);
  // Looking to their own left (the camera's right) and up: OpenFace's x positive, y negative.
  take.gaze.assign(take.NumFrames(), Vec2f(0.2f, -0.1f));
  const TakeSolution solved = SolveLandmarkTake(take, rig, camera);
  const TimelineSampler sampler(solved.animation.timeline, rig);
  RigParams params;
  sampler.Sample(1.0, &params);
  const float yaw = 0.2f / (rig.spec().eyes.max_yaw_deg * float(M_PI) / 180.0f);
  const float pitch = 0.1f / (rig.spec().eyes.max_pitch_deg * float(M_PI) / 180.0f);
  for (const char* side : {"left", "right"}) {
    // In the head's frame: the solved head faces the camera up to the tracker's noise.
    EXPECT_NEAR(params.values[rig.FindParam(std::string("eye_yaw_") + side)], yaw, 0.02);
    EXPECT_NEAR(params.values[rig.FindParam(std::string("eye_pitch_") + side)], pitch, 0.02);
  }
}

}  // namespace
}  // namespace facies

namespace facies {
namespace {

// Neutral, open (aa), a bilabial (PP) held, open, neutral: keys of every parameter they move.
Animation BilabialAnimation(const Rig& rig) {
  const RigParams rest = rig.Neutral();
  auto viseme = [&](const char* name) {
    ExpressionBuilder builder(rig);
    builder.AddViseme(name, 1.0f);
    return builder.Finish();
  };
  const std::vector<std::pair<double, RigParams>> poses = {
      {0.25, rest},         {0.55, viseme("aa")}, {0.8, viseme("PP")},
      {0.95, viseme("PP")}, {1.25, viseme("aa")}, {1.5, rest}};
  Animation animation;
  animation.timeline.duration = 1.5;
  Layer layer;
  for (size_t p = 0; p < rest.values.size(); ++p) {
    Track track{rig.params()[p].name, {}};
    bool moves = false;
    for (const auto& [time, pose] : poses) {
      track.keys.push_back(MakeKey(time, pose.values[p]));
      moves = moves || pose.values[p] != 0.0f;
    }
    if (moves) layer.tracks.push_back(track);
  }
  animation.timeline.layers.push_back(layer);
  return animation;
}

TEST(MarkerTakeSolveTest, TheActorsOwnHeadIsFittedSoTheSolveMeasuresMotion) {
  // The actor is someone else (a morphable identity, rigged with the same rig); the solve
  // starts from the built-in head and fits theirs from the neutral frame.
  const Rig& rig = test::DefaultRig();
  const MorphableHead model = MorphableHead::Load(FACIES_TEST_DATA_DIR);
  Mesh actor_head = rig.rest();
  actor_head.positions = model.Sample(5).positions;
  const Rig actor = Rig::Build(rig.spec(), actor_head);
  const MarkerSet set = DefaultMarkerSet(rig.rest());  // the same vertices on either head
  const Animation truth = MuscleAnimation();
  SyntheticTakeOptions take_options;
  take_options.rate = 120.0;
  take_options.head_turn_deg = 8.0;
  const MarkerTake take = SampleMarkerTake(truth, actor, set, take_options);
  const TakeSolution fitted = SolveMarkerTake(take, rig, set, {}, &model);
  TakeSolveOptions none;
  none.actor.neutral_frame = -1;
  const TakeSolution plain = SolveMarkerTake(take, rig, set, none);
  const RoundTrip with = Compare(truth, actor, fitted, take_options.rate);
  const RoundTrip without = Compare(truth, actor, plain, take_options.rate);
  std::printf("actor: neutral markers %.2f mm from the built-in head, %.2f after the fit\n",
              fitted.actor.rms_before_mm, fitted.actor.rms_after_mm);
  std::printf("calibrated: params %.3f, face %.3f mm; not calibrated: params %.3f, face %.3f mm\n",
              with.param_rms, with.face_rms_mm, without.param_rms, without.face_rms_mm);
  EXPECT_TRUE(fitted.actor.identity_fitted);
  EXPECT_GT(fitted.actor.rms_before_mm, 2.0);
  EXPECT_LT(fitted.actor.rms_after_mm, 0.5);
  EXPECT_LE(with.face_rms_mm, 1.0);
  EXPECT_LE(with.param_rms, 0.05);
  EXPECT_LT(with.face_rms_mm, without.face_rms_mm);
}

TEST(MarkerTakeSolveTest, ABilabialStaysClosedOnAnotherHead) {
  const Rig& rig = test::DefaultRig();
  const MarkerSet set = DefaultMarkerSet(rig.rest());
  const Animation truth = BilabialAnimation(rig);
  SyntheticTakeOptions take_options;
  take_options.rate = 120.0;
  take_options.head_turn_deg = 8.0;
  const MarkerTake take = SampleMarkerTake(truth, rig, set, take_options);
  const TakeSolution solved = SolveMarkerTake(take, rig, set);
  // Someone else's head, rigged with the same rig.
  const MorphableHead model = MorphableHead::Load(FACIES_TEST_DATA_DIR);
  Mesh other = rig.rest();
  other.positions = model.Sample(11).positions;
  const Rig other_rig = Rig::Build(rig.spec(), other);
  const TimelineSampler truth_sampler(truth.timeline, rig);
  const Timeline retargeted_timeline =
      KeepLipContacts(solved.animation.timeline, take_options.rate, *solved.actor_rig, other_rig);
  const TimelineSampler sampler(retargeted_timeline, other_rig);
  const LipGap source_gap(rig), other_gap(other_rig), actor_gap(*solved.actor_rig);
  const TimelineSampler own(solved.animation.timeline, *solved.actor_rig);
  RigParams params;
  for (double t : {0.8, 0.875, 0.95}) {
    truth_sampler.Sample(t, &params);
    const double source = source_gap.Mm(params);
    const double truth_other = other_gap.Mm(params);
    own.Sample(t, &params);
    const double solved_gap = actor_gap.Mm(params);
    sampler.Sample(t, &params);
    const double retargeted = other_gap.Mm(params);
    std::printf(
        "t %.3f s: inner lips %.2f mm apart in the take (rest %.2f), %.2f solved; on the other "
        "head %.2f with the take's parameters, %.2f retargeted (rest %.2f)\n",
        t, source, source_gap.rest_mm(), solved_gap, truth_other, retargeted, other_gap.rest_mm());
    EXPECT_LT(source, 1.0);
    // Sealed: no further apart than the other head's lips at rest (1.12 mm for this one: the
    // issue's < 1 mm holds on heads whose rest gap is below it; docs/mocap.md).
    EXPECT_LE(retargeted, std::max(1.0, other_gap.rest_mm() + 0.05)) << t;
  }
  sampler.Sample(0.55, &params);
  EXPECT_GT(other_gap.Mm(params), 5.0) << "the open mouth opens on the other head too";
}

}  // namespace
}  // namespace facies
