#include "facies/mocap/take_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/mocap/lip_contact.h"
#include "facies/mocap/synthetic_take.h"
#include "frame_timeline.h"

namespace facies {
namespace {

constexpr double kDegrees = 3.14159265358979323846 / 180.0;

// The rig's head turn for a rotation in the rig's frame: R = Ry(yaw) Rx(-pitch) Rz(-roll), as
// the rig's head stage composes it; degrees.
Eigen::Vector3d HeadAngles(const Eigen::Matrix3d& r) {
  const double b = std::asin(std::clamp(-r(1, 2), -1.0, 1.0));
  const double a = std::atan2(r(0, 2), r(2, 2));
  const double c = std::atan2(r(1, 0), r(1, 1));
  return Eigen::Vector3d(a, -b, -c) / kDegrees;
}

void SetHead(const Rig& rig, const Eigen::Vector3d& degrees, RigParams* params) {
  const HeadSpec& head = rig.spec().head;
  const float limits[3] = {head.max_yaw_deg, head.max_pitch_deg, head.max_roll_deg};
  const char* names[3] = {"head_yaw", "head_pitch", "head_roll"};
  for (int k = 0; k < 3; ++k) {
    const int i = rig.FindParam(names[k]);
    if (i >= 0)
      params->values[i] = static_cast<float>(std::clamp(degrees(k) / limits[k], -1.0, 1.0));
  }
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The take's frames at whole multiples of 1 / rate from its first: each frame in the slot of
// its time (the first one there wins), empty slots missing (NaN points, confidence 0).
LandmarkTake OnEvenGrid(const LandmarkTake& take) {
  const int frames = take.NumFrames();
  if (frames == 0) return take;
  const double t0 = take.times.front();
  const int64_t slots = std::llround((take.times.back() - t0) * take.rate) + 1;
  if (slots == frames) return take;
  CheckTiming(static_cast<double>(slots - 1) / take.rate, take.rate, "landmark take");
  LandmarkTake out;
  out.rate = take.rate;
  out.times.resize(slots);
  for (int64_t k = 0; k < slots; ++k) out.times[k] = t0 + static_cast<double>(k) / take.rate;
  out.points.assign(slots * kTrackedLandmarks, Vec2f::Constant(NAN));
  out.confidence.assign(slots, 0.0f);
  if (!take.points_3d.empty())
    out.points_3d.assign(slots * kTrackedLandmarks, Vec3f::Constant(NAN));
  if (!take.gaze.empty()) out.gaze.assign(slots, Vec2f::Constant(NAN));
  std::vector<char> taken(slots, 0);
  for (int f = 0; f < frames; ++f) {
    const int64_t k =
        std::clamp<int64_t>(std::llround((take.times[f] - t0) * take.rate), 0, slots - 1);
    if (taken[k]) continue;
    taken[k] = 1;
    out.confidence[k] = take.confidence[f];
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      out.points[k * kTrackedLandmarks + i] = take.At(f, i);
      if (!take.points_3d.empty())
        out.points_3d[k * kTrackedLandmarks + i] =
            take.points_3d[static_cast<size_t>(f) * kTrackedLandmarks + i];
    }
    if (!take.gaze.empty()) out.gaze[k] = take.gaze[f];
  }
  return out;
}

void ThrowIfNothingSolved(const TakeSolution& solution, const std::string& why) {
  for (const TakeFrame& frame : solution.frames) {
    if (!frame.held) return;
  }
  throw Error("nothing to solve in " + std::to_string(solution.frames.size()) + " frames: " + why);
}

// Lips that touch in the solve (within lip_contact_mm of their rest gap: the noise of the
// markers leaves them a little apart) are sealed on the rig itself (lip_contact.h).
Timeline SealedLips(Timeline timeline, double rate, const Rig& rig,
                    const TakeSolveOptions& options) {
  if (!(options.lip_contact_mm > 0) || rig.rest().landmarks.size() != 68) return timeline;
  return KeepLipContacts(timeline, rate, rig, rig, options.lip_contact_mm);
}

void Progress(const TakeSolveOptions& options, int done, int frames) {
  if (options.progress) options.progress(done, frames);
}

}  // namespace

std::string TakeSolution::Summary() const {
  std::vector<double> rms, head;
  int held = 0;
  size_t worst = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].held) {
      ++held;
      continue;
    }
    rms.push_back(frames[f].fit.rms);
    head.push_back(frames[f].head.rms);
    if (frames[f].fit.rms > frames[worst].fit.rms || frames[worst].held) worst = f;
  }
  char text[400];
  std::snprintf(text, sizeof text,
                "%zu frames in %.2f s (%.0f frames/s); median RMS %.3f, worst %.3f at %.3f s "
                "(%s); median head-fit RMS %.3f; %d frames held",
                frames.size(), seconds, seconds > 0 ? frames.size() / seconds : 0.0, Median(rms),
                frames.empty() ? 0.0 : frames[worst].fit.rms,
                frames.empty() ? 0.0 : frames[worst].time,
                frames.empty() ? "-" : frames[worst].worst.c_str(), Median(head), held);
  return text;
}

std::string TakeSolution::FrameTable() const {
  std::string out =
      "time_s\trms\tworst\tworst_residual\tused\thead_yaw_deg\thead_pitch_deg\t"
      "head_roll_deg\thead_rms\n";
  char line[300];
  for (const TakeFrame& f : frames) {
    std::snprintf(line, sizeof line, "%.4f\t%.3f\t%s\t%.3f\t%d\t%.2f\t%.2f\t%.2f\t%.3f%s\n", f.time,
                  f.fit.rms, f.worst.empty() ? "-" : f.worst.c_str(), f.fit.worst_residual,
                  f.fit.used, f.head_angles_deg.x(), f.head_angles_deg.y(), f.head_angles_deg.z(),
                  f.head.rms, f.held ? "\theld" : "");
    out += line;
  }
  return out;
}

TakeSolution SolveMarkerTake(const MarkerTake& measured, const Rig& rig, const MarkerSet& set,
                             const TakeSolveOptions& options, const MorphableHead* model) {
  const auto started = std::chrono::steady_clock::now();
  measured.Validate("marker take");
  MarkerTake take = measured;
  FillShortGaps(options.fill_gaps_s, &take);
  LowPassFilter(std::min(options.filter_hz < 0 ? 10.0 : options.filter_hz, 0.45 * take.rate),
                &take);
  options.solve.Check();
  TakeSolution solution;
  solution.actor = CalibrateActor(rig, set, take, options.actor, model);
  const MarkerActor& actor = solution.actor;
  solution.actor_rig = actor.rig;
  const Rig& solved_rig = *actor.rig;
  PointSolver solver(solved_rig, actor.skin_points, options.solve);
  const double mm = 1000.0 * rig.rest().MetersPerUnitOrCm();
  const double u = actor.units_per_take_unit;
  const int frames = take.NumFrames();
  Progress(options, 0, frames);
  RigParams params = solved_rig.Neutral();
  std::vector<std::vector<float>> values;
  values.reserve(frames);
  RigidPose pose;
  bool have_pose = false;
  Eigen::Matrix3d reference = Eigen::Matrix3d::Identity();
  bool have_reference = false;
  const int neutral = std::max(0, options.actor.neutral_frame);
  std::vector<Eigen::Vector3d> rigid(actor.rigid_columns.size());
  Eigen::Matrix3Xd targets(3, actor.skin_columns.size());
  std::vector<double> weights(actor.skin_columns.size());
  // The neutral frame's orientation first, so head angles are relative to it from frame 0.
  for (int pass = 0; pass < 2; ++pass) {
    const int first = pass == 0 ? neutral : 0,
              last = pass == 0 ? std::min(neutral + 1, frames) : frames;
    for (int f = first; f < last; ++f) {
      for (size_t i = 0; i < rigid.size(); ++i) {
        const int c = actor.rigid_columns[i];
        rigid[i] = take.Valid(f, c) ? Eigen::Vector3d(u * take.At(f, c).cast<double>())
                                    : Eigen::Vector3d::Constant(NAN);
      }
      TakeFrame frame;
      frame.time = f / take.rate;
      frame.head = FitHeadPose(actor.rigid_points, rigid, options.rigid_outlier_mm / mm);
      // A slipped marker stays out of the solve too.
      if (frame.head.ok && frame.head.rejected >= 0)
        rigid[frame.head.rejected] = Eigen::Vector3d::Constant(NAN);
      if (frame.head.ok) {
        pose = frame.head.pose, have_pose = true;
        frame.head.rms *= mm;
      }
      if (pass == 0) {
        if (frame.head.ok) reference = pose.rotation, have_reference = true;
        continue;
      }
      if (!have_reference && have_pose) reference = pose.rotation, have_reference = true;
      bool any = false;
      for (size_t i = 0; i < actor.skin_columns.size(); ++i) {
        const int c = actor.skin_columns[i];
        const bool valid = have_pose && take.Valid(f, c);
        targets.col(i) = valid ? Eigen::Vector3d(u * take.At(f, c).cast<double>())
                               : Eigen::Vector3d::Constant(NAN);
        weights[i] = !valid ? 0.0 : measured.Valid(f, c) ? 1.0 : options.filled_weight;
        any = any || valid;
      }
      frame.held = !any;
      if (any) {
        // The rigid markers place the head; the skin refines it with the parameters.
        frame.fit = solver.Solve3d(targets, weights, &params, &pose, actor.rigid_points, rigid);
        if (frame.fit.worst >= 0) frame.worst = actor.skin_names[frame.fit.worst];
      }
      if (have_pose) frame.head_angles_deg = HeadAngles(reference.transpose() * pose.rotation);
      RigParams out = params;
      if (options.head_tracks) SetHead(solved_rig, frame.head_angles_deg, &out);
      values.push_back(out.values);
      solution.frames.push_back(frame);
      Progress(options, f + 1, frames);
    }
  }
  ThrowIfNothingSolved(solution, "no frame has 3 rigid markers and a skin marker seen");
  solution.animation.timeline = SealedLips(internal::FrameTimeline(solved_rig, values, take.rate),
                                           take.rate, solved_rig, options);
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solution;
}

TakeSolution SolveLandmarkTake(const LandmarkTake& tracked, const Rig& rig,
                               const TrackingCamera& tracking, const TakeSolveOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  tracked.Validate("landmark take");
  // A tracker that lost the face leaves rows out: the frames go onto an even grid at the take's
  // rate, lost ones missing, so that the animation keeps the video's time.
  const LandmarkTake even = OnEvenGrid(tracked);
  LandmarkTake take = even;
  FillShortGaps(options.fill_gaps_s, &take);
  LowPassFilter(std::min(options.filter_hz < 0 ? 6.0 : options.filter_hz, 0.45 * take.rate), &take);
  options.solve.Check();
  const std::vector<Landmark>& landmarks = rig.rest().landmarks;
  if (landmarks.size() != static_cast<size_t>(kTrackedLandmarks))
    throw Error("the rig's head needs its 68 landmarks to follow a tracker's take, it has " +
                std::to_string(landmarks.size()));
  const Camera& camera = tracking.camera;
  std::vector<SolvePoint> points;
  std::vector<double> landmark_weight;
  for (const Landmark& l : landmarks) {
    points.push_back({{l.vertex}, {1.0f}, Vec3f::Zero()});
    landmark_weight.push_back(points.size() <= 17 ? options.contour_weight : 1.0);
  }
  const int frames = take.NumFrames();
  TakeSolution solution;
  solution.actor_rig = std::make_shared<Rig>(rig);
  Progress(options, 0, frames);
  auto pixels_of = [&](int f, Eigen::Matrix2Xd* pixels, std::vector<double>* weights) {
    int seen = 0;
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      const Vec2f& p = take.At(f, i);
      pixels->col(i) = p.cast<double>();
      const double measured = even.At(f, i).allFinite() ? 1.0 : options.filled_weight;
      (*weights)[i] = p.allFinite() ? measured * landmark_weight[i] * take.confidence[f] : 0.0;
      seen += p.allFinite();
    }
    return seen;
  };
  Eigen::Matrix2Xd pixels(2, kTrackedLandmarks);
  std::vector<double> weights(kTrackedLandmarks);
  // A first pose for a frame: the face toward the camera at the depth its eye span says.
  auto initial_pose = [&](int f) {
    RigidPose pose;
    pose.rotation = FacingCamera();
    const Eigen::Vector3d a = rig.rest().positions.row(landmarks[36].vertex).cast<double>();
    const Eigen::Vector3d b = rig.rest().positions.row(landmarks[45].vertex).cast<double>();
    const Vec2f pa = take.At(f, 36), pb = take.At(f, 45);
    double depth = 10.0 * rig.face_scale();
    if (pa.allFinite() && pb.allFinite() && (pa - pb).norm() > 1.0f)
      depth = camera.intrinsics.fx * (a - b).norm() / (pa - pb).cast<double>().norm();
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    Eigen::Vector3d model = Eigen::Vector3d::Zero();
    int n = 0;
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      if (!take.At(f, i).allFinite()) continue;
      centre += take.At(f, i).cast<double>();
      model += rig.rest().positions.row(landmarks[i].vertex).cast<double>();
      ++n;
    }
    centre /= std::max(n, 1);
    model /= std::max(n, 1);
    const Eigen::Vector3d at((centre.x() - camera.intrinsics.cx) / camera.intrinsics.fx * depth,
                             (centre.y() - camera.intrinsics.cy) / camera.intrinsics.fy * depth,
                             depth);
    pose.translation = at - pose.rotation * model;
    return pose;
  };
  MarkerSolveOptions pose_only = options.solve;
  pose_only.fixed = {"*"};
  pose_only.iterations = 30;
  // The actor: each landmark's offset, across the view, from where the tracker puts it on
  // this face at the neutral frame (the pose solved alone, the face at rest).
  const int neutral = options.actor.neutral_frame;
  RigidPose reference_pose;
  bool have_reference = false;
  if (neutral >= frames)
    throw Error("neutral frame " + std::to_string(neutral) + ": the take has " +
                std::to_string(frames) + " frames (0.." + std::to_string(frames - 1) + ")");
  if (neutral >= 0 && pixels_of(neutral, &pixels, &weights) >= 20) {
    // Each frame of the held neutral face (0.2 s) placed alone, its misses averaged: one
    // frame's tracker noise would otherwise be taken for the actor's shape.
    PointSolver placing(rig, points, pose_only);
    const RigParams rest = rig.Neutral();
    const Eigen::Matrix3Xd at = placing.Points(rest);
    const int window = std::max(
        1, std::min(frames - neutral,
                    static_cast<int>(std::lround(options.actor.neutral_seconds * take.rate))));
    std::vector<Eigen::Vector3d> sum(kTrackedLandmarks, Eigen::Vector3d::Zero());
    std::vector<Eigen::Vector2d> sum_px(kTrackedLandmarks, Eigen::Vector2d::Zero());
    std::vector<int> count(kTrackedLandmarks, 0);
    RigidPose pose = initial_pose(neutral);
    for (int f = neutral; f < neutral + window; ++f) {
      if (pixels_of(f, &pixels, &weights) < 20) continue;
      RigParams still = rest;
      placing.Solve2d(camera, pixels, weights, &pose, &still);
      if (f == neutral) reference_pose = pose, have_reference = true;
      for (int i = 0; i < kTrackedLandmarks; ++i) {
        if (weights[i] == 0.0) continue;
        const Eigen::Vector3d c = pose.Apply(at.col(i));
        const Eigen::Vector2d miss = pixels.col(i) - camera.Project(c);
        const Eigen::Vector3d across(miss.x() * c.z() / camera.intrinsics.fx,
                                     miss.y() * c.z() / camera.intrinsics.fy, 0.0);
        sum[i] += pose.rotation.transpose() * across;
        sum_px[i] += miss;
        ++count[i];
      }
    }
    // A mean miss is the actor's shape only where it stands out of the tracker's noise: each
    // is shrunk by max(0, 1 - (2 sigma)^2 / |miss|^2), sigma the noise of a mean of `count`
    // frames (James and Stein's estimator, at two standard deviations), so that on a face the
    // rig fits a neutral's noise is not taken for its shape.
    for (int i = 0; i < kTrackedLandmarks; ++i) {
      if (count[i] == 0) continue;
      const double sigma = options.solve.noise_px / std::sqrt(static_cast<double>(count[i]));
      const double miss2 = (sum_px[i] / count[i]).squaredNorm();
      const double keep = miss2 > 0 ? std::max(0.0, 1.0 - 4.0 * sigma * sigma / miss2) : 0.0;
      points[i].offset = (keep * sum[i] / count[i]).cast<float>();
    }
  }
  PointSolver solver(rig, points, options.solve);
  PointSolver placing(rig, points, pose_only);
  RigParams params = rig.Neutral();
  RigidPose pose;
  bool have_pose = false;
  std::vector<std::vector<float>> values;
  values.reserve(frames);
  const int yaw[2] = {rig.FindParam("eye_yaw_left"), rig.FindParam("eye_yaw_right")};
  const int pitch[2] = {rig.FindParam("eye_pitch_left"), rig.FindParam("eye_pitch_right")};
  for (int f = 0; f < frames; ++f) {
    TakeFrame frame;
    frame.time = take.times[f];
    const int seen = pixels_of(f, &pixels, &weights);
    frame.held = seen < 20 || take.confidence[f] <= 0.0f;
    if (!frame.held) {
      if (!have_pose) {
        pose = initial_pose(f);
        RigParams rest = params;
        placing.Solve2d(camera, pixels, weights, &pose, &rest);
        have_pose = true;
      }
      frame.fit = solver.Solve2d(camera, pixels, weights, &pose, &params);
      frame.worst = frame.fit.worst >= 0 ? "landmark " + std::to_string(frame.fit.worst) : "";
      frame.head.pose = pose;
      frame.head.ok = true;
      frame.head.used = frame.fit.used;
      if (!have_reference) reference_pose = pose, have_reference = true;
      frame.head_angles_deg = HeadAngles(reference_pose.rotation.transpose() * pose.rotation);
    }
    RigParams out = params;
    if (!take.gaze.empty() && take.gaze[f].allFinite() && have_pose) {
      // OpenFace's angles are the gaze's direction in the camera's frame (x right, y down,
      // looking along -z toward the camera: x = atan2(g.x, -g.z), y = atan2(g.y, -g.z));
      // turned into the head's frame, so a head turn is not counted twice.
      const Eigen::Vector3d in_camera =
          Eigen::Vector3d(std::tan(take.gaze[f].x()), std::tan(take.gaze[f].y()), -1.0)
              .normalized();
      const Eigen::Vector3d g = pose.rotation.transpose() * in_camera;
      // The rig's yaw turns +z toward +x (the subject's left), its pitch up toward +y.
      const double yaw_rad = std::atan2(g.x(), g.z());
      const double pitch_rad = std::atan2(g.y(), std::hypot(g.x(), g.z()));
      const EyesSpec& eyes = rig.spec().eyes;
      for (int e = 0; e < 2; ++e) {
        if (yaw[e] >= 0)
          out.values[yaw[e]] =
              static_cast<float>(std::clamp(yaw_rad / (eyes.max_yaw_deg * kDegrees), -1.0, 1.0));
        if (pitch[e] >= 0)
          out.values[pitch[e]] = static_cast<float>(
              std::clamp(pitch_rad / (eyes.max_pitch_deg * kDegrees), -1.0, 1.0));
      }
    }
    if (options.head_tracks) SetHead(rig, frame.head_angles_deg, &out);
    values.push_back(out.values);
    solution.frames.push_back(frame);
    Progress(options, f + 1, frames);
  }
  ThrowIfNothingSolved(solution, "the tracker found the face (20 landmarks or more) in no frame");
  solution.animation.timeline =
      SealedLips(internal::FrameTimeline(rig, values, take.rate), take.rate, rig, options);
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solution;
}

}  // namespace facies
