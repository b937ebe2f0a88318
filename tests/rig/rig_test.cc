#include "facies/rig/rig.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "facies/core/kd_tree.h"
#include "facies/model/ict_head.h"
#include "facies/rig/rig_params.h"
#include "facies/rig/rig_spec.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

class RigTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new Mesh(LoadBuiltinHead(kData));
    spec_ = new RigSpec(ReadRigSpec(kData / "rigs" / "ict_default.json"));
    rig_ = new Rig(Rig::Build(*spec_, *head_));
  }
  static void TearDownTestSuite() {
    delete rig_;
    delete spec_;
    delete head_;
  }
  static Positions Displacement(const RigParams& params) {
    Positions posed;
    rig_->Deform(params, &posed);
    return posed - rig_->rest().positions;
  }
  static RigParams With(std::initializer_list<std::pair<const char*, float>> values) {
    RigParams params = rig_->Neutral();
    for (const auto& [name, value] : values) {
      const int index = rig_->FindParam(name);
      EXPECT_GE(index, 0) << name;
      params.values[index] = value;
    }
    return params;
  }
  static Vec3f At(IctLandmark landmark, const Positions& positions) {
    return positions.row(IctLandmarkVertex(landmark));
  }
  static Mesh* head_;
  static RigSpec* spec_;
  static Rig* rig_;
};
Mesh* RigTest::head_ = nullptr;
RigSpec* RigTest::spec_ = nullptr;
Rig* RigTest::rig_ = nullptr;

TEST_F(RigTest, NeutralIsTheRestPose) {
  EXPECT_EQ(Displacement(rig_->Neutral()).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_NEAR(rig_->face_scale(), 8.918f, 1e-3f);
}

// The kit's head is symmetric to about 5e-3 cm (a few lid points differ by that much).
// Mirror the subject's left half onto the right, part by part, so that the test measures the
// rig's symmetry and not the mesh's; `twin` gets each vertex's mirror image.
Mesh Symmetrize(const Mesh& head, std::vector<int>* twin) {
  Mesh out = head;
  twin->assign(head.NumVertices(), -1);
  for (const IctPartRange& range : kIctParts) {
    if (range.first_face < 0) continue;  // nested parts are covered by their parent
    // The twin of a left part's vertex is in the right part.
    const std::string mirror_name = MirrorName(range.name);
    const IctPartRange* mirror = &range;
    for (const IctPartRange& other : kIctParts) {
      if (!mirror_name.empty() && other.name == mirror_name) mirror = &other;
    }
    const int count = mirror->last_vertex - mirror->first_vertex + 1;
    Positions points(count, 3);
    for (int i = 0; i < count; ++i) points.row(i) = head.positions.row(mirror->first_vertex + i);
    const KdTree tree(points);
    for (int v = range.first_vertex; v <= range.last_vertex; ++v) {
      const Vec3f mirrored(-head.positions(v, 0), head.positions(v, 1), head.positions(v, 2));
      const Neighbor n = tree.Nearest(mirrored);
      if (n.squared_distance < 1e-4f) (*twin)[v] = mirror->first_vertex + n.index;  // 0.01 cm
    }
  }
  // Only mutual pairs count: a vertex whose image's image is itself.
  std::vector<int> mutual(twin->size(), -1);
  for (size_t v = 0; v < twin->size(); ++v) {
    const int t = (*twin)[v];
    if (t >= 0 && (*twin)[t] == static_cast<int>(v)) mutual[v] = t;
  }
  *twin = mutual;
  for (int v = 0; v < head.NumVertices(); ++v) {
    const int t = (*twin)[v];
    if (t < 0) continue;
    if (t == v) out.positions(v, 0) = 0.0f;
    if (head.positions(v, 0) > 0 && t != v) {
      out.positions.row(t) << -head.positions(v, 0), head.positions(v, 1), head.positions(v, 2);
    }
  }
  return out;
}

TEST_F(RigTest, LeftAndRightTwinsMirrorEachOther) {
  std::vector<int> twin;
  const Mesh symmetric = Symmetrize(*head_, &twin);
  const Rig rig = Rig::Build(*spec_, symmetric);
  auto displacement = [&](const std::string& name, float value = 1.0f) {
    RigParams params = rig.Neutral();
    params.values[rig.FindParam(name)] = value;
    Positions posed;
    rig.Deform(params, &posed);
    return Positions(posed - symmetric.positions);
  };
  std::vector<std::string> left;
  for (const RigParam& param : rig.params()) {
    if (param.name.find("left") != std::string::npos) left.push_back(param.name);
  }
  for (const std::string& name : left) {
    const float tolerance = 1e-5f * rig.face_scale();
    // Yaw is toward the subject's left for both eyes: its mirror image is the opposite value.
    const float mirrored_value = name.find("yaw") != std::string::npos ? -1.0f : 1.0f;
    const Positions left_d = displacement(name),
                    right_d = displacement(MirrorName(name), mirrored_value);
    int checked = 0;
    for (int v = 0; v < symmetric.NumVertices(); ++v) {
      if (twin[v] < 0 || left_d.row(v).squaredNorm() == 0.0f) continue;
      const Vec3f expected(-left_d(v, 0), left_d(v, 1), left_d(v, 2));
      ASSERT_LT((Vec3f(right_d.row(twin[v])) - expected).norm(), tolerance)
          << name << " vertex " << v;
      ++checked;
    }
    EXPECT_GT(checked, 10) << name;
  }
  EXPECT_GE(left.size(), 20u);  // every paired muscle, lid and eye control
}

TEST_F(RigTest, LowerLipMusclesNeverMoveTheUpperLipAndViceVersa) {
  RigParams lower = rig_->Neutral(), upper = rig_->Neutral();
  int lower_count = 0, upper_count = 0;
  for (size_t m = 0; m < spec_->muscles.size(); ++m) {
    if (spec_->muscles[m].region == MuscleRegion::kLowerLip) lower.values[m] = 1.0f, ++lower_count;
    if (spec_->muscles[m].region == MuscleRegion::kUpperLip) upper.values[m] = 1.0f, ++upper_count;
  }
  ASSERT_GE(lower_count, 3);
  ASSERT_GE(upper_count, 5);
  const Positions from_lower = Displacement(lower), from_upper = Displacement(upper);
  const std::vector<float>& side = rig_->regions().lip_side;
  int upper_lip = 0, lower_lip = 0;
  for (int v = 0; v < from_lower.rows(); ++v) {
    if (side[v] < 0) continue;
    if (side[v] <= 0.5f) {
      ++upper_lip;
      ASSERT_EQ(from_lower.row(v).squaredNorm(), 0.0f) << "upper-lip side vertex " << v;
    }
    if (side[v] >= 0.5f) {
      ++lower_lip;
      ASSERT_EQ(from_upper.row(v).squaredNorm(), 0.0f) << "lower-lip side vertex " << v;
    }
  }
  EXPECT_GT(upper_lip, 1000);
  EXPECT_GT(lower_lip, 1000);
  // And they do move their own lip.
  EXPECT_GT(from_lower.row(IctLandmarkVertex(kLowerLipOuterCenter)).norm(), 0.05f);
  EXPECT_GT(from_upper.row(IctLandmarkVertex(kUpperLipRightPeak)).norm(), 0.05f);
}

TEST_F(RigTest, TheSkullAndUpperTeethNeverMove) {
  RigParams all = rig_->Neutral();
  for (size_t i = 0; i < all.values.size(); ++i) all.values[i] = rig_->params()[i].max;
  // The head's rigid turn moves the skull by design; everything else must not.
  for (const char* head : {"head_yaw", "head_pitch", "head_roll"})
    all.values[rig_->FindParam(head)] = 0.0f;
  const Positions d = Displacement(all);
  for (std::string_view part : {ict_part::kUpperTeeth, ict_part::kHeadAndNeck}) {
    for (int32_t v : head_->GetPart(part).vertices)
      ASSERT_EQ(d.row(v).squaredNorm(), 0.0f) << part << " " << v;
  }
  int rigid = 0;
  for (int32_t v : head_->GetPart(ict_part::kRigid).vertices) {
    if (v <= 9408) continue;  // the kit also lists a few skin points of the chin
    ASSERT_EQ(d.row(v).squaredNorm(), 0.0f) << "rigid vertex " << v;
    ++rigid;
  }
  EXPECT_GT(rigid, 1400);
}

TEST_F(RigTest, NoNanForAnyContractionInRange) {
  std::mt19937_64 engine(3);
  for (int trial = 0; trial < 40; ++trial) {
    RigParams params = rig_->Neutral();
    for (size_t i = 0; i < params.values.size(); ++i) {
      const RigParam& p = rig_->params()[i];
      const int pick = trial % 3;
      params.values[i] = pick == 0   ? p.min
                         : pick == 1 ? p.max
                                     : std::uniform_real_distribution<float>(p.min, p.max)(engine);
    }
    rig_->CheckParams(params);
    ASSERT_TRUE(Displacement(params).allFinite()) << "trial " << trial;
  }
}

TEST_F(RigTest, FullJawOpeningOpensTheLipsWithoutTeethPassingThrough) {
  const Positions& rest = rig_->rest().positions;
  Positions open;
  rig_->Deform(With({{"jaw_open", 1.0f}}), &open);
  const float gap = At(kUpperLipInnerCenter, open).y() - At(kLowerLipInnerCenter, open).y();
  EXPECT_GE(gap, 2.5f);
  EXPECT_LE(gap, 4.5f);
  // The front teeth stay behind the lips that cover them.
  auto front_of = [&](std::string_view part, const Positions& p) {
    float z = -1e9f;
    for (int32_t v : head_->GetPart(part).vertices) {
      if (std::abs(rest(v, 0)) < 1.0f) z = std::max(z, p(v, 2));
    }
    return z;
  };
  for (const Positions* p : {&rest, static_cast<const Positions*>(&open)}) {
    EXPECT_LT(front_of(ict_part::kLowerTeeth, *p), At(kLowerLipInnerCenter, *p).z());
    EXPECT_LT(front_of(ict_part::kUpperTeeth, *p), At(kUpperLipInnerCenter, *p).z());
  }
  // The lower front teeth went down with the jaw.
  int32_t tooth = -1;
  for (int32_t v : head_->GetPart(ict_part::kLowerTeeth).vertices) {
    if (tooth < 0 || rest(v, 2) > rest(tooth, 2)) tooth = v;
  }
  EXPECT_LT(open(tooth, 1), rest(tooth, 1) - 2.0f);
}

TEST_F(RigTest, IndependentContractionsAddUpAndSequentialOnesDoNot) {
  const RigParams both = With({{"zygomaticus_major_left", 1.0f}, {"risorius_left", 1.0f}});
  const Positions sum = Displacement(With({{"zygomaticus_major_left", 1.0f}})) +
                        Displacement(With({{"risorius_left", 1.0f}}));
  EXPECT_LT((Displacement(both) - sum).cwiseAbs().maxCoeff(), 1e-5f);

  RigSpec sequential = *spec_;
  sequential.combine = CombineMode::kSequential;
  const Rig waters = Rig::Build(sequential, *head_);
  Positions in_order;
  waters.Deform(both, &in_order);
  std::swap(sequential.muscles[waters.FindParam("zygomaticus_major_left")],
            sequential.muscles[waters.FindParam("risorius_left")]);
  const Rig swapped = Rig::Build(sequential, *head_);
  RigParams swapped_both = swapped.Neutral();
  swapped_both.values[swapped.FindParam("zygomaticus_major_left")] = 1.0f;
  swapped_both.values[swapped.FindParam("risorius_left")] = 1.0f;
  Positions reversed;
  swapped.Deform(swapped_both, &reversed);
  // Where the two zones overlap (the mouth corner), the order matters in Waters' original.
  const int corner = IctLandmarkVertex(kLeftMouthCorner);
  EXPECT_GT((in_order.row(corner) - reversed.row(corner)).norm(), 1e-4f);
  EXPECT_GT((in_order - head_->positions - sum).cwiseAbs().maxCoeff(), 1e-4f);
}

TEST_F(RigTest, LeeModelIsSelectablePerRig) {
  RigSpec lee = *spec_;
  lee.linear_model = LinearModel::kLee;
  const Rig rig = Rig::Build(lee, *head_);
  RigParams params = rig.Neutral();
  params.values[rig.FindParam("zygomaticus_major_left")] = 1.0f;
  Positions posed;
  rig.Deform(params, &posed);
  const Positions d = posed - head_->positions;
  const Positions waters = Displacement(With({{"zygomaticus_major_left", 1.0f}}));
  EXPECT_TRUE(d.allFinite());
  EXPECT_GT(d.row(IctLandmarkVertex(kLeftMouthCorner)).norm(), 0.1f);
  EXPECT_GT((d - waters).cwiseAbs().maxCoeff(), 1e-3f);
}

TEST_F(RigTest, DeformAllocatesNothingOnceSized) {
  Positions posed;
  rig_->Deform(With({{"jaw_open", 0.5f}}), &posed);
  const float* data = posed.data();
  rig_->Deform(With({{"eyelid_blink_left", 1.0f}}), &posed);
  EXPECT_EQ(posed.data(), data);
}

TEST_F(RigTest, BlinkClosesTheLidOverTheEye) {
  Positions closed;
  rig_->Deform(With({{"eyelid_blink_left", 1.0f}}), &closed);
  const float rest_gap =
      At(kLeftEyeUpperInner, head_->positions).y() - At(kLeftEyeLowerInner, head_->positions).y();
  const float closed_gap = At(kLeftEyeUpperInner, closed).y() - At(kLeftEyeLowerInner, closed).y();
  EXPECT_GT(rest_gap, 0.5f);
  EXPECT_LT(std::abs(closed_gap), 0.15f * rest_gap);
  // The right eye did not move.
  EXPECT_EQ(At(kRightEyeUpperInner, closed), At(kRightEyeUpperInner, head_->positions));
}

TEST_F(RigTest, TheRigFindsItsPartsByRole) {
  // The head with every part but the face (which the rig file's muscles name) and every
  // material renamed, roles kept: the eyes, lids, lips, jaw and tongue move exactly as before.
  Mesh renamed = *head_;
  for (size_t i = 0; i < renamed.parts.size(); ++i) {
    if (renamed.parts[i].name != ict_part::kFace)
      renamed.parts[i].name = "part " + std::to_string(i);
  }
  for (size_t i = 0; i < renamed.materials.size(); ++i)
    renamed.materials[i].name = "material " + std::to_string(i);
  const Rig rig = Rig::Build(*spec_, renamed);
  const RigParams params = With({{"eyelid_blink_left", 0.7f},
                                 {"eye_yaw_right", 0.5f},
                                 {"eye_pitch_left", -0.4f},
                                 {"jaw_open", 0.6f},
                                 {"tongue_out", 0.5f},
                                 {"zygomaticus_major_left", 0.8f}});
  Positions expected, posed;
  rig_->Deform(params, &expected);
  rig.Deform(params, &posed);
  EXPECT_EQ((expected - posed).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_NE((expected - head_->positions).cwiseAbs().maxCoeff(), 0.0f);
  // Without the eyeballs' roles the rig has no eyes: their parameters move nothing.
  Mesh no_eyes = renamed;
  for (Part& part : no_eyes.parts) {
    if (part.role == PartRole::kEyeball) part.role = PartRole::kNone;
  }
  Positions still;
  Rig::Build(*spec_, no_eyes).Deform(With({{"eye_yaw_left", 1.0f}}), &still);
  EXPECT_EQ((still - head_->positions).cwiseAbs().maxCoeff(), 0.0f);
}

TEST_F(RigTest, ThreadsGiveTheSameResult) {
  RigParams params = rig_->Neutral();
  for (size_t i = 0; i < params.values.size(); ++i) params.values[i] = 0.5f * rig_->params()[i].max;
  Positions single, threaded;
  rig_->Deform(params, &single);
  ThreadPool pool(2);
  rig_->Deform(params, &threaded, &pool);
  EXPECT_EQ((single - threaded).cwiseAbs().maxCoeff(), 0.0f);
}

TEST_F(RigTest, TongueComesOutWithTheJaw) {
  const Positions d = Displacement(With({{"tongue_out", 1.0f}}));
  float forward = 0.0f;
  for (int32_t v : head_->GetPart(ict_part::kGumsAndTongue).vertices)
    forward = std::max(forward, d(v, 2));
  EXPECT_GT(forward, 1.5f);  // cm
  for (int32_t v : head_->GetPart(ict_part::kFace).vertices)
    ASSERT_EQ(d.row(v).squaredNorm(), 0.0f);
}

TEST_F(RigTest, TheHeadTurnsRigidlyAndTheNeckBaseStays) {
  Positions turned;
  rig_->Deform(With({{"head_yaw", 1.0f}}), &turned);
  const Positions& rest = rig_->rest().positions;
  // The two eye corners keep their distance (rigid) and the nose swings toward +x.
  EXPECT_NEAR((At(kLeftEyeOuterCorner, turned) - At(kRightEyeOuterCorner, turned)).norm(),
              rig_->face_scale(), 1e-3f);
  EXPECT_GT(At(kNoseTip, turned).x(), 4.0f);
  float lowest_moved = 0.0f;
  for (int v = 0; v < rest.rows(); ++v) {
    if (rest(v, 1) < -17.0f)
      lowest_moved = std::max(lowest_moved, (turned.row(v) - rest.row(v)).norm());
  }
  EXPECT_EQ(lowest_moved, 0.0f);  // the base of the neck
}

TEST_F(RigTest, ParamsAreCheckedByName) {
  RigParams params = With({{"jaw_side", -1.0f}});
  rig_->CheckParams(params);
  params.values[rig_->FindParam("jaw_open")] = 1.5f;
  EXPECT_THAT(test::ErrorOf([&] { rig_->CheckParams(params); }),
              HasSubstr("jaw_open = 1.500000 is outside [0"));
  EXPECT_EQ(rig_->FindParam("nope"), -1);
}

// Parke's direct parameters: each moves its own feature the way its name says, and nothing
// outside its region (the ellipsoid's fall-off, or its mirror image for a symmetric one).
TEST_F(RigTest, DirectParametersMoveTheirFeatureAndNothingElse) {
  ASSERT_FALSE(spec_->direct.empty());
  const float s = rig_->face_scale();
  for (const DirectSpec& d : spec_->direct) {
    std::vector<Vec3f> centres = {
        rig_->rest().positions.row(rig_->rest().GetLandmark(d.centre.landmark).vertex) +
        s * d.centre.offset.transpose()};
    if (d.symmetric) {
      const RigPoint m = MirrorPoint(d.centre);
      centres.push_back(rig_->rest().positions.row(rig_->rest().GetLandmark(m.landmark).vertex) +
                        s * m.offset.transpose());
    }
    for (float value : {d.min, d.max}) {
      const Positions moved = Displacement(With({{d.name.c_str(), value}}));
      int count = 0;
      for (int v = 0; v < moved.rows(); ++v) {
        if (moved.row(v).squaredNorm() == 0.0f) continue;
        ++count;
        float nearest = 1e9f;
        for (const Vec3f& c : centres) {
          const Vec3f p = rig_->rest().positions.row(v);
          nearest = std::min(nearest, (p - c).cwiseQuotient(s * d.radii).norm());
        }
        ASSERT_LE(nearest, d.falloff + 1e-4f) << d.name << " vertex " << v;
      }
      EXPECT_GT(count, 20) << d.name;
    }
  }
  using L = IctLandmark;
  const Positions& rest = rig_->rest().positions;
  auto moved = [&](std::initializer_list<std::pair<const char*, float>> values) {
    Positions posed;
    rig_->Deform(With(values), &posed);
    return posed;
  };
  // The arch lifts the middle of the brow more than its ends, on its side only.
  const Positions arch = moved({{"brow_arch_left", 1.0f}});
  const float lift = At(L::kLeftBrowCenter, arch).y() - At(L::kLeftBrowCenter, rest).y();
  EXPECT_GT(lift, 0.05f * s);
  EXPECT_LT(At(L::kLeftBrowInner, arch).y() - At(L::kLeftBrowInner, rest).y(), 0.5f * lift);
  EXPECT_LT(At(L::kLeftBrowOuter, arch).y() - At(L::kLeftBrowOuter, rest).y(), 0.5f * lift);
  EXPECT_EQ(At(L::kRightBrowCenter, arch), At(L::kRightBrowCenter, rest));
  // Separation moves the inner brows apart (positive) or together (negative), symmetrically.
  auto brow_gap = [&](const Positions& p) {
    return At(L::kLeftBrowInner, p).x() - At(L::kRightBrowInner, p).x();
  };
  EXPECT_GT(brow_gap(moved({{"brow_separation", 1.0f}})), brow_gap(rest) + 0.05f * s);
  EXPECT_LT(brow_gap(moved({{"brow_separation", -1.0f}})), brow_gap(rest) - 0.05f * s);
  auto mouth_width = [&](const Positions& p) {
    return At(L::kLeftMouthCorner, p).x() - At(L::kRightMouthCorner, p).x();
  };
  EXPECT_GT(mouth_width(moved({{"mouth_width", 1.0f}})), 1.1f * mouth_width(rest));
  EXPECT_LT(mouth_width(moved({{"mouth_width", -1.0f}})), 0.9f * mouth_width(rest));
  // The upper lip rises and the lower lip stays.
  const Positions raised = moved({{"upper_lip_raise", 1.0f}});
  EXPECT_GT(At(L::kUpperLipOuterCenter, raised).y() - At(L::kUpperLipOuterCenter, rest).y(),
            0.04f * s);
  EXPECT_EQ(At(L::kLowerLipOuterCenter, raised), At(L::kLowerLipOuterCenter, rest));
  // A corner up or down, the other corner where it was.
  for (float value : {1.0f, -1.0f}) {
    const Positions corner = moved({{"mouth_corner_left", value}});
    EXPECT_GT(value * (At(L::kLeftMouthCorner, corner).y() - At(L::kLeftMouthCorner, rest).y()),
              0.03f * s);
    EXPECT_EQ(At(L::kRightMouthCorner, corner), At(L::kRightMouthCorner, rest));
  }
  // They come after the head's parameters, and refuse a name the rig already has.
  EXPECT_GT(rig_->FindParam("brow_arch_left"), rig_->FindParam("head_roll"));
  RigSpec clash = *spec_;
  clash.direct[0].name = "jaw_open";
  EXPECT_THAT(test::ErrorOf([&] { Rig::Build(clash, *head_); }),
              HasSubstr("direct parameter 'jaw_open': the rig already has a parameter so named"));
}

// The parameter table is the stages' declared layouts, one after another, in a fixed order.
TEST_F(RigTest, ParamLayoutIsTheStagesInOrder) {
  const std::vector<RigParamRange>& layout = rig_->param_layout();
  std::vector<std::string> stages;
  int next = 0;
  for (const RigParamRange& range : layout) {
    stages.push_back(range.stage);
    EXPECT_EQ(range.first, next) << range.stage;
    next += range.count;
  }
  EXPECT_EQ(next, static_cast<int>(rig_->params().size()));
  EXPECT_EQ(stages, (std::vector<std::string>{"muscles", "jaw", "tongue", "eye_left", "eye_right",
                                              "head", "direct"}));
  EXPECT_EQ(layout[0].count, static_cast<int>(spec_->muscles.size()));
  EXPECT_EQ(layout[6].count, static_cast<int>(spec_->direct.size()));
  const std::vector<std::vector<RigParam>> declared = {
      JawParams(), TongueParams(), EyeParams("left"), EyeParams("right"), HeadParams()};
  for (size_t s = 0; s < declared.size(); ++s) {
    const RigParamRange& range = layout[s + 1];
    ASSERT_EQ(range.count, static_cast<int>(declared[s].size())) << range.stage;
    for (int i = 0; i < range.count; ++i) {
      const RigParam& param = rig_->params()[range.first + i];
      EXPECT_EQ(param.name, declared[s][i].name);
      EXPECT_EQ(param.min, declared[s][i].min) << param.name;
      EXPECT_EQ(param.max, declared[s][i].max) << param.name;
    }
  }
  EXPECT_EQ(rig_->params()[layout[1].first].name, kJawOpen);
  EXPECT_EQ(rig_->params()[layout[2].first].name, kTongueOut);
  EXPECT_EQ(rig_->params()[layout[5].first].name, "head_yaw");
}

// The reach of the head, gaze and tongue is the spec's: half the reach at full value is the
// default reach at half value.
TEST_F(RigTest, StageLimitsComeFromTheSpec) {
  RigSpec half = *spec_;
  half.head.max_yaw_deg /= 2;
  half.head.max_roll_deg /= 2;
  half.eyes.max_yaw_deg /= 2;
  half.eyes.max_wide_deg /= 2;
  half.tongue.max_out /= 2;
  const Rig rig = Rig::Build(half, *head_);
  const char* names[] = {"head_yaw", "head_roll", "eye_yaw_left", "eyelid_wide_right",
                         "tongue_out"};
  RigParams full = rig.Neutral(), halfway = rig_->Neutral();
  for (const char* name : names) {
    full.values[rig.FindParam(name)] = 1.0f;
    halfway.values[rig_->FindParam(name)] = 0.5f;
  }
  Positions a, b;
  rig.Deform(full, &a);
  rig_->Deform(halfway, &b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_GT((a - head_->positions).cwiseAbs().maxCoeff(), 1.0f);  // cm: it did move
}

// Other lids without a rebuild (what the calibration poses) are the rig built with them; a
// blink's medial slide moves each lid toward its inner corner.
TEST_F(RigTest, WithEyesIsTheRigBuiltWithThoseEyes) {
  RigSpec other = *spec_;
  other.eyes.upper_follow_down = 0.9f;
  other.eyes.blink_medial = 0.03f;
  other.eyes.squint_lower = 0.5f;
  const Rig built = Rig::Build(other, *head_);
  const Rig swapped = rig_->WithEyes(other.eyes);
  EXPECT_TRUE(swapped.spec().eyes == other.eyes);
  RigParams params = rig_->Neutral();
  for (const char* name : {"eyelid_blink_left", "eyelid_squint_right", "eye_pitch_left"})
    params.values[rig_->FindParam(name)] = name[4] == 'p' ? -0.7f : 0.6f;
  Positions a, b, plain;
  built.Deform(params, &a);
  swapped.Deform(params, &b);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0f);

  RigSpec slid = *spec_;
  slid.eyes.blink_medial = 0.03f;
  RigParams blink = rig_->Neutral();
  blink.values[rig_->FindParam("eyelid_blink_left")] = 1.0f;
  blink.values[rig_->FindParam("eyelid_blink_right")] = 1.0f;
  rig_->WithEyes(slid.eyes).Deform(blink, &a);
  rig_->Deform(blink, &plain);
  for (const auto& [landmark, inward] :
       {std::pair{"left_eye_upper_outer", -1.0f}, std::pair{"right_eye_upper_outer", 1.0f}}) {
    const int v = head_->FindLandmark(landmark)->vertex;
    EXPECT_GT(inward * (a(v, 0) - plain(v, 0)), 0.1f) << landmark;  // cm toward the nose
  }
}

// Passive tissue moves with the muscles that drive it: its contraction is its own parameter
// plus weight x each driver's, clamped to its range; a driver must be a muscle of its own.
TEST_F(RigTest, DrivenTissueFollowsItsDrivers) {
  RigSpec spec = *spec_;
  MuscleSpec tissue;
  tissue.name = "cheek_tissue";
  SheetMuscleSpec sheet;
  sheet.bone = {"left_eye_outer_corner", Vec3f::Zero()};
  sheet.skin = {"jaw_left_3", Vec3f(-0.17f, 0.16f, 0.23f)};
  sheet.semi_a = 0.4f, sheet.semi_b = 0.5f, sheet.max_pull = 0.08f;
  tissue.kind = sheet;
  RigSpec free = spec;
  free.muscles.push_back(tissue);
  tissue.driven_by = {{"zygomaticus_major_left", 0.5f}, {"orbicularis_oculi_left", 1.0f}};
  spec.muscles.push_back(tissue);
  const Rig driven = Rig::Build(spec, *head_), own = Rig::Build(free, *head_);
  const int m = driven.FindParam("cheek_tissue");
  RigParams p = driven.Neutral();
  p.values[driven.FindParam("zygomaticus_major_left")] = 0.6f;
  EXPECT_FLOAT_EQ(driven.Contraction(p, m), 0.3f);
  RigParams q = p;
  q.values[m] = 0.3f;  // the same contraction, given as the tissue's own parameter
  Positions a, b;
  driven.Deform(p, &a);
  own.Deform(q, &b);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_GT((a - head_->positions).cwiseAbs().maxCoeff(), 0.1f);
  p.values[driven.FindParam("orbicularis_oculi_left")] = 1.0f;
  EXPECT_FLOAT_EQ(driven.Contraction(p, m), 1.0f);  // 1.3, clamped

  RigSpec bad = spec;
  bad.muscles.back().driven_by = {{"third_cheek", 1.0f}};
  EXPECT_EQ(test::ErrorOf([&] { Rig::Build(bad, *head_); }),
            "rig 'ict_default': muscle 'cheek_tissue': driven_by: 'third_cheek': no such muscle");
  bad.muscles.back().driven_by = {{"cheek_tissue", 1.0f}};
  EXPECT_EQ(test::ErrorOf([&] { Rig::Build(bad, *head_); }),
            "rig 'ict_default': muscle 'cheek_tissue': driven_by: 'cheek_tissue': a driver must "
            "be a muscle of its own, not driven");
}

TEST_F(RigTest, UnknownLandmarkNamesTheMuscle) {
  RigSpec bad = *spec_;
  std::get<LinearMuscleSpec>(bad.muscles[3].kind).skin.landmark = "third_eye";
  EXPECT_EQ(test::ErrorOf([&] { Rig::Build(bad, *head_); }),
            "rig 'ict_default': muscle '" + bad.muscles[3].name +
                "': skin: unknown landmark 'third_eye'");
}

}  // namespace
}  // namespace facies
