// Performance capture in a few calls: a smile recorded as a capture system would (the default
// 30 markers at 120 Hz, 0.5 mm of noise, the head turning), written as C3D, read back, solved
// into the rig's muscles and written as a GLB; then how far the solved smile is from the truth.
#include <cstdio>

#include "facies/anim/animation_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/mocap/marker_io.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/take_solve.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig_spec.h"

int main() {
  const facies::Rig rig = facies::Rig::Build(facies::DefaultRigSpec(), facies::LoadBuiltinHead());
  const facies::MarkerSet markers = facies::DefaultMarkerSet(rig.rest());

  // The truth: a neutral face held, then a smile and back.
  facies::Animation smile;
  smile.timeline.duration = 1.5;
  facies::Layer layer;
  layer.tracks.push_back(
      {"emotion:happiness",
       {facies::MakeKey(0.3, 0.0f), facies::MakeKey(0.8, 1.0f), facies::MakeKey(1.3, 0.0f)}});
  smile.timeline.layers.push_back(layer);
  facies::SyntheticTakeOptions capture;
  capture.head_turn_deg = 10.0;
  facies::WriteMarkerTake(facies::SampleMarkerTake(smile, rig, markers, capture), "smile.c3d");
  std::printf("wrote smile.c3d\n");

  // What a user does with a real take.
  const facies::MarkerTake take = facies::ReadMarkerTake("smile.c3d");
  const facies::MorphableHead model = facies::MorphableHead::Load();
  const facies::TakeSolution solved = facies::SolveMarkerTake(take, rig, markers, {}, &model);
  std::printf("%s\n", solved.Summary().c_str());
  const facies::AnimationWriteSummary written =
      facies::WriteAnimation(solved.animation, rig, "smile.glb");
  for (const auto& file : written.files) std::printf("wrote %s\n", file.c_str());

  // The mouth corner at the smile's peak, truth and solved (mm above rest).
  const facies::TimelineSampler truth(smile.timeline, rig);
  const facies::TimelineSampler back(solved.animation.timeline, *solved.actor_rig);
  facies::RigParams a, b;
  truth.Sample(0.8, &a);
  back.Sample(0.8, &b);
  for (const char* turn : {"head_yaw", "head_pitch", "head_roll"})  // the take's head motion
    b.values[rig.FindParam(turn)] = 0.0f;
  const int corner = rig.rest().GetLandmark("left_mouth_corner").vertex;
  const float rest = rig.rest().positions(corner, 1);
  std::printf("left mouth corner at the peak: %.1f mm up in the truth, %.1f mm solved\n",
              10.0f * (rig.Pose(a).positions(corner, 1) - rest),
              10.0f * (solved.actor_rig->Pose(b).positions(corner, 1) - rest));
}
