#include "facies/speech/coarticulation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "facies/anim/animation_export.h"
#include "facies/anim/arkit_retarget.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/model/ict_head.h"
#include "facies/rig/expressions.h"
#include "facies/speech/synthesizer.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::DefaultRig;
using ::testing::HasSubstr;

struct Spoken {
  Utterance utterance;
  VisemeSequence visemes;
  Timeline timeline;
};

Spoken Say(const std::string& text, const CoarticulationOptions& options = {}) {
  Spoken s;
  s.utterance = Synthesize(text);
  s.visemes = ToVisemes(s.utterance.phonemes);
  s.timeline = SpeechTimeline(s.utterance, s.visemes, DefaultRig(), options);
  return s;
}

Positions PoseAt(const Timeline& timeline, double t) {
  const TimelineSampler sampler(timeline, DefaultRig());
  RigParams params;
  sampler.Sample(t, &params);
  Positions positions;
  DefaultRig().Deform(params, &positions);
  return positions;
}

// The distance between the inner lips at the midline, in mm (the head is in cm).
float InnerLipGapMm(const Positions& positions) {
  const Vec3f upper = positions.row(IctLandmarkVertex(IctLandmark::kUpperLipInnerCenter));
  const Vec3f lower = positions.row(IctLandmarkVertex(IctLandmark::kLowerLipInnerCenter));
  return 10.0f * (upper - lower).norm();
}

std::vector<double> CentresOf(const VisemeSequence& seq, Viseme viseme) {
  std::vector<double> out;
  for (const VisemeSegment& s : seq.segments) {
    if (s.viseme == viseme) out.push_back(s.Centre());
  }
  return out;
}

TEST(CoarticulationTest, BilabialsCloseTheLips) {
  for (const char* text : {"bob", "mama", "apple pie", "Maybe my baby premieres in Bombay."}) {
    const Spoken s = Say(text);
    const std::vector<double> centres = CentresOf(s.visemes, Viseme::kPP);
    ASSERT_FALSE(centres.empty()) << text;
    float widest_open = 0.0f;
    for (double t = 0; t < s.timeline.duration; t += 0.02)
      widest_open = std::max(widest_open, InnerLipGapMm(PoseAt(s.timeline, t)));
    EXPECT_GT(widest_open, 3.0f) << text << ": the mouth opens between the closures";
    for (double t : centres) {
      EXPECT_LT(InnerLipGapMm(PoseAt(s.timeline, t)), 1.0f) << text << " at " << t << " s";
    }
  }
}

// The mean vertical gap of the three inner-lip pairs (61-67, 62-66, 63-65), in mm.
float InnerLipGapVerticalMm(const Positions& p) {
  const std::pair<IctLandmark, IctLandmark> pairs[] = {
      {IctLandmark::kUpperLipInnerLeft, IctLandmark::kLowerLipInnerLeft},
      {IctLandmark::kUpperLipInnerCenter, IctLandmark::kLowerLipInnerCenter},
      {IctLandmark::kUpperLipInnerRight, IctLandmark::kLowerLipInnerRight}};
  float sum = 0.0f;
  for (const auto& [upper, lower] : pairs)
    sum += p(IctLandmarkVertex(upper), 1) - p(IctLandmarkVertex(lower), 1);
  return 10.0f * sum / 3.0f;
}

// Positions of a morph-target animation at t: base + sum_k w_k(t) target_k, the weights
// interpolated linearly between keys (as an engine plays a LINEAR glTF channel).
Positions MorphPoseAt(const GltfScene& scene, double t) {
  const MorphAnimation& a = scene.animations.at(0);
  const auto next = std::upper_bound(a.times.begin(), a.times.end(), static_cast<float>(t));
  const size_t i =
      std::min<size_t>(std::max<ptrdiff_t>(next - a.times.begin(), 1), a.times.size() - 1);
  const float t0 = a.times[i - 1], t1 = a.times[i];
  const float u = std::clamp(static_cast<float>((t - t0) / (t1 - t0)), 0.0f, 1.0f);
  Positions p = scene.mesh.positions;
  for (size_t k = 0; k < scene.mesh.morph_targets.size(); ++k) {
    const float w = (1 - u) * a.weights(i - 1, k) + u * a.weights(i, k);
    if (w != 0.0f) p += w * scene.mesh.morph_targets[k].deltas;
  }
  return p;
}

TEST(CoarticulationTest, BilabialsSealInTheRigAndInTheArkitExport) {
  // At each bilabial's core the inner lips are at most at their rest gap: in the rig (from half
  // a 30 fps frame before the centre to half a frame after), and in the ARKit morph-target
  // animation as an engine plays it.
  const float rest_gap = InnerLipGapVerticalMm(DefaultRig().rest().positions);
  int bilabials = 0, sealed_rig = 0, sealed_arkit = 0;
  for (const char* text : {"Bob bought a big blue balloon.", "Maybe my baby premieres in Bombay.",
                           "mama, bob, papa.", "apple pie"}) {
    const Spoken s = Say(text);
    const Timeline arkit = RetargetToArkit(s.timeline, DefaultRig(), 30.0);
    const GltfScene scene = MakeArkitAnimation(DefaultRig(), arkit, 30.0);
    for (double centre : CentresOf(s.visemes, Viseme::kPP)) {
      float rig = -1e9f, exported = -1e9f;
      // The rig holds the seal for a 30 fps frame either way; the export, keyed at 30 fps,
      // interpolates between the frames around the centre.
      for (double t : {centre - 1.0 / 60, centre, centre + 1.0 / 60})
        rig = std::max(rig, InnerLipGapVerticalMm(PoseAt(s.timeline, t)));
      exported = InnerLipGapVerticalMm(MorphPoseAt(scene, centre));
      std::printf("%s at %.3f s: rig %.2f mm, ARKit GLB %.2f mm (rest %.2f)\n", text, centre, rig,
                  exported, rest_gap);
      ++bilabials;
      sealed_rig += rig <= rest_gap + 0.05f;
      sealed_arkit += exported <= rest_gap + 0.05f;
    }
  }
  std::printf("sealed: rig %d of %d, ARKit GLB %d of %d\n", sealed_rig, bilabials, sealed_arkit,
              bilabials);
  EXPECT_GE(sealed_rig, 0.95 * bilabials);
  EXPECT_GE(sealed_arkit, 0.95 * bilabials);
}

TEST(CoarticulationTest, WithoutTheConstraintBilabialsBetweenOpenVowelsStayOpen) {
  // What the constraint is for: dominance blending alone leaves "papa"'s p partly open.
  CoarticulationOptions loose;
  loose.constraints = false;
  const Spoken s = Say("papa", loose);
  float worst = 0.0f;
  for (double t : CentresOf(s.visemes, Viseme::kPP))
    worst = std::max(worst, InnerLipGapMm(PoseAt(s.timeline, t)));
  EXPECT_GT(worst, 1.0f);
}

TEST(CoarticulationTest, LabiodentalsBringTheLowerLipToTheUpperTeeth) {
  const Mesh& head = DefaultRig().rest();
  const std::vector<int32_t>& teeth = head.GetPart("upper_teeth").vertices;
  auto lip_to_teeth_mm = [&](const Positions& positions) {
    const Vec3f lip = positions.row(IctLandmarkVertex(IctLandmark::kLowerLipInnerCenter));
    float best = 1e9f;
    for (int32_t v : teeth) best = std::min(best, (Vec3f(positions.row(v)) - lip).norm());
    return 10.0f * best;
  };
  const float rest = lip_to_teeth_mm(head.positions);
  const Spoken s = Say("five very fine vases");
  const std::vector<double> centres = CentresOf(s.visemes, Viseme::kFF);
  ASSERT_GE(centres.size(), 4u);
  for (double t : centres) {
    EXPECT_LT(lip_to_teeth_mm(PoseAt(s.timeline, t)), 0.6f * rest) << t;
  }
}

float MaxJawDuring(const Spoken& s, Viseme vowel) {
  const int jaw = DefaultRig().FindParam("jaw_open");
  const TimelineSampler sampler(s.timeline, DefaultRig());
  RigParams params;
  float best = 0.0f;
  for (const VisemeSegment& segment : s.visemes.segments) {
    if (segment.viseme != vowel) continue;
    for (double t = segment.start; t <= segment.end; t += 0.005) {
      sampler.Sample(t, &params);
      best = std::max(best, params.values[jaw]);
    }
  }
  return best;
}

TEST(CoarticulationTest, OpenVowelsOpenTheJawMoreThanCloseOnes) {
  const float father = MaxJawDuring(Say("father"), Viseme::kAa);
  const float see = MaxJawDuring(Say("see"), Viseme::kIh);
  EXPECT_GT(father, 0.3f);
  EXPECT_GT(father, 1.5f * see);
}

TEST(CoarticulationTest, TheJawNeverOutrunsItsSpeedLimit) {
  CoarticulationOptions options;
  const Spoken s = Say("Papa, bob, mama: a ball, a map, a bat!", options);
  const int jaw = DefaultRig().FindParam("jaw_open");
  const TimelineSampler sampler(s.timeline, DefaultRig());
  RigParams params;
  const double dt = 0.002;
  float previous = 0.0f, fastest = 0.0f;
  for (double t = 0; t <= s.timeline.duration; t += dt) {
    sampler.Sample(t, &params);
    if (t > 0) fastest = std::max(fastest, std::abs(params.values[jaw] - previous) / float(dt));
    previous = params.values[jaw];
  }
  EXPECT_LE(fastest, options.max_jaw_speed * 1.01f);
  EXPECT_GT(fastest, 0.3f * options.max_jaw_speed);  // it does move briskly
}

TEST(CoarticulationTest, TimelineLastsAsLongAsTheAudio) {
  const Spoken s = Say("The timeline ends with the sound, within one frame.");
  EXPECT_NEAR(s.timeline.duration, s.utterance.Duration(), 1.0 / 30);
  const TimelineSampler sampler(s.timeline, DefaultRig());
  // The last frame is within one frame of the end of the sound.
  EXPECT_NEAR((sampler.NumFrames(30) - 1) / 30.0, s.utterance.Duration(), 1.0 / 30 + 1e-9);
  for (const Layer& layer : s.timeline.layers) {
    for (const Track& track : layer.tracks) {
      ASSERT_FALSE(track.keys.empty());
      EXPECT_NEAR(track.keys.back().time, s.utterance.Duration(), 1e-6) << track.name;
    }
  }
  s.timeline.Validate("speech");
}

TEST(CoarticulationTest, AnticipationRoundsTheLipsBeforeTheVowel) {
  // In "sue" the rounding of u starts during s (Cohen and Massaro's anticipatory
  // coarticulation); in "see" it does not.
  auto rounding_during_s = [](const char* text) {
    const Spoken s = Say(text);
    const int pucker = DefaultRig().FindParam("incisivus_labii");
    const TimelineSampler sampler(s.timeline, DefaultRig());
    RigParams params;
    for (const VisemeSegment& segment : s.visemes.segments) {
      if (segment.viseme == Viseme::kSS) {
        sampler.Sample(segment.Centre(), &params);
        return params.values[pucker];
      }
    }
    ADD_FAILURE() << "no s in " << text;
    return 0.0f;
  };
  EXPECT_GT(rounding_during_s("sue"), 0.2f);
  EXPECT_LT(rounding_during_s("see"), 0.1f);
}

TEST(CoarticulationTest, EmphasisOpensLouderVowelsWider) {
  Spoken s = Say("ah, ah, ah, ah, ah");
  CoarticulationOptions flat;
  flat.emphasis = 0.0f;
  // Make the last "ah" louder in the audio: its jaw opens more with emphasis only.
  Audio louder = s.utterance.audio;
  double split = 0.0;
  for (const VisemeSegment& segment : s.visemes.segments) {
    if (segment.viseme == Viseme::kAa) split = segment.start - 0.05;
  }
  for (size_t i = static_cast<size_t>(split * louder.sample_rate); i < louder.samples.size(); ++i)
    louder.samples[i] *= 2.0f;
  const Layer plain = Coarticulate(s.visemes, louder, DefaultRig(), flat);
  const Layer stressed = Coarticulate(s.visemes, louder, DefaultRig(), {});
  auto peak_after = [&](const Layer& layer, double from) {
    float best = 0.0f;
    for (const Track& track : layer.tracks) {
      if (track.name != "jaw_open") continue;
      for (double t = from; t < s.utterance.Duration(); t += 0.005)
        best = std::max(best, track.Evaluate(t));
    }
    return best;
  };
  EXPECT_GT(peak_after(stressed, split), 1.05f * peak_after(plain, split));
}

TEST(CoarticulationTest, RigsWithoutVisemesAreRefused) {
  RigSpec spec = DefaultRig().spec();
  spec.visemes.clear();
  const Rig rig = Rig::Build(spec, DefaultRig().rest());
  const Spoken s = Say("hi");
  EXPECT_THAT(test::ErrorOf([&] { Coarticulate(s.visemes, s.utterance.audio, rig); }),
              HasSubstr("visemes.sil: missing"));
  CoarticulationOptions bad;
  bad.anticipation_rate = -1;
  EXPECT_THAT(test::ErrorOf([&] { Coarticulate(s.visemes, s.utterance.audio, DefaultRig(), bad); }),
              HasSubstr("anticipation_rate"));
}

TEST(ArkitRetargetTest, RecoversTheWeightsOfAnArkitPose) {
  const Rig& rig = DefaultRig();
  const ArkitRetargeter retargeter(rig);
  std::array<float, 52> truth{};
  const auto& names = ArkitBlendshapeNames();
  auto index = [&](const char* name) {
    return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  truth[index("jawOpen")] = 0.5f;
  truth[index("mouthSmileLeft")] = 0.3f;
  truth[index("browInnerUp")] = 0.7f;
  std::array<float, 52> fitted{};
  retargeter.Fit(retargeter.Apply(truth), &fitted);
  const RigParams a = retargeter.Apply(truth), b = retargeter.Apply(fitted);
  for (size_t p = 0; p < a.values.size(); ++p) EXPECT_NEAR(a.values[p], b.values[p], 0.01f) << p;
  EXPECT_NEAR(fitted[index("jawOpen")], 0.5f, 0.01f);
}

TEST(ArkitRetargetTest, SpeechBecomesArkitTracks) {
  const Spoken s = Say("Hello, how are you?");
  const Timeline arkit = RetargetToArkit(s.timeline, DefaultRig(), 30);
  ASSERT_EQ(arkit.layers.size(), 1u);
  std::vector<std::string> names;
  for (const Track& track : arkit.layers[0].tracks) names.push_back(track.name);
  EXPECT_THAT(names, ::testing::Contains("arkit:jawOpen"));
  EXPECT_THAT(names, ::testing::Contains("arkit:mouthPucker"));
  for (const Track& track : arkit.layers[0].tracks) {
    EXPECT_TRUE(track.name.starts_with("arkit:"));
  }
}

}  // namespace
}  // namespace facies
