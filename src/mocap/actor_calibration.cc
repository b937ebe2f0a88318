#include "facies/mocap/actor_calibration.h"

#include <Eigen/Geometry>
#include <cmath>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/model/face_fit.h"

namespace facies {
namespace {

// A marker's position on a head: the weighted skin point raised by its height along the
// normal, or its rigid point.
Eigen::Vector3d OnHead(const MarkerPlacement& marker, const Mesh& head, const Positions& normals) {
  if (marker.vertices.empty()) return marker.point.cast<double>();
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < marker.vertices.size(); ++k) {
    p += marker.weights[k] * head.positions.row(marker.vertices[k]).cast<double>().transpose();
    n += marker.weights[k] * normals.row(marker.vertices[k]).cast<double>().transpose();
  }
  if (n.norm() > 0) p += marker.height * n.normalized();
  return p;
}

Eigen::Vector3d Normal(const MarkerPlacement& marker, const Positions& normals) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < marker.vertices.size(); ++k)
    n += marker.weights[k] * normals.row(marker.vertices[k]).cast<double>().transpose();
  return n.norm() > 0 ? n.normalized() : n;
}

double Rms(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
  return a.empty() ? 0.0 : std::sqrt(sum / a.size());
}

}  // namespace

MarkerActor CalibrateActor(const Rig& rig, const MarkerSet& set, const MarkerTake& take,
                           const ActorCalibrationOptions& options, const MorphableHead* model) {
  MarkerActor actor;
  const double take_mpu = take.meters_per_unit > 0 ? take.meters_per_unit : 0.001;
  const double rig_mpu = rig.rest().MetersPerUnitOrCm();
  actor.units_per_take_unit = take_mpu / rig_mpu;
  const double mm = rig_mpu * 1000.0;
  std::vector<const MarkerPlacement*> rigid, skin;
  // A marker counts when the take has it and sees it at least once.
  auto ever_seen = [&](int column) {
    for (int f = 0; f < take.NumFrames(); ++f) {
      if (take.Valid(f, column)) return true;
    }
    return false;
  };
  for (const std::string& label : take.labels) {
    const MarkerPlacement* marker = set.Find(label);
    const int column = take.FindMarker(label);
    if (marker == nullptr || !ever_seen(column)) {
      (marker == nullptr ? actor.unused : actor.never_seen).push_back(label);
      continue;
    }
    (marker->rigid ? actor.rigid_columns : actor.skin_columns).push_back(column);
    (marker->rigid ? actor.rigid_names : actor.skin_names).push_back(label);
    (marker->rigid ? rigid : skin).push_back(marker);
  }
  if (rigid.size() < 3) {
    std::string all, missing;
    for (const MarkerPlacement& m : set.markers) {
      if (!m.rigid) continue;
      all += (all.empty() ? "" : ", ") + m.name;
      const int column = take.FindMarker(m.name);
      if (column < 0 || !ever_seen(column)) missing += (missing.empty() ? "" : ", ") + m.name;
    }
    throw Error("the take has " + std::to_string(rigid.size()) +
                " of the marker set's rigid markers (" + all + "; not in the take or never seen: " +
                (missing.empty() ? std::string("none") : missing) +
                "): the head's pose needs at least 3");
  }
  if (skin.empty()) throw Error("the take has none of the marker set's skin markers");

  const Mesh& rest = rig.rest();
  std::vector<Eigen::Vector3d> rigid_rest;
  for (const MarkerPlacement* m : rigid) rigid_rest.push_back(OnHead(*m, rest, rig.rest_normals()));
  if (options.neutral_frame < 0) {
    actor.rig = std::make_shared<Rig>(rig);
    actor.rigid_points = rigid_rest;
    for (const MarkerPlacement* m : skin) {
      actor.skin_points.push_back(
          {m->vertices, m->weights, (m->height * Normal(*m, rig.rest_normals())).cast<float>()});
    }
    return actor;
  }
  if (options.neutral_frame >= take.NumFrames())
    throw Error("neutral frame " + std::to_string(options.neutral_frame) + ": the take has " +
                std::to_string(take.NumFrames()) + " frames (0.." +
                std::to_string(take.NumFrames() - 1) + ")");
  const int f = options.neutral_frame;
  auto measured = [&](int column) {
    return take.Valid(f, column)
               ? Eigen::Vector3d(actor.units_per_take_unit * take.At(f, column).cast<double>())
               : Eigen::Vector3d::Constant(NAN);
  };
  // The neutral frame in the rig's frame: the rigid motion that best takes every marker on the
  // input head to the measured one (the actor's size stays: no scale).
  std::vector<Eigen::Vector3d> from, to;
  for (size_t i = 0; i < rigid.size(); ++i) {
    from.push_back(rigid_rest[i]);
    to.push_back(measured(actor.rigid_columns[i]));
  }
  for (size_t i = 0; i < skin.size(); ++i) {
    from.push_back(OnHead(*skin[i], rest, rig.rest_normals()));
    to.push_back(measured(actor.skin_columns[i]));
  }
  const HeadPoseFit neutral = FitHeadPose(from, to, 1e30);
  if (!neutral.ok)
    throw Error("neutral frame " + std::to_string(f) +
                ": too few markers to place the head (it needs 3 not on a line)");
  std::vector<Eigen::Vector3d> in_rig(to.size());
  for (size_t i = 0; i < to.size(); ++i) in_rig[i] = neutral.pose.Invert(to[i]);
  // The actor holds the neutral face for a moment: the mean over that window (each frame's
  // head motion removed by its rigid markers), so that one frame's noise is not taken for
  // the actor's shape.
  const int window =
      std::max(1, std::min(take.NumFrames() - f,
                           static_cast<int>(std::lround(options.neutral_seconds * take.rate))));
  if (window > 1) {
    const std::vector<Eigen::Vector3d> reference(in_rig.begin(), in_rig.begin() + rigid.size());
    std::vector<Eigen::Vector3d> sum(to.size(), Eigen::Vector3d::Zero()), seen(rigid.size());
    std::vector<int> count(to.size(), 0);
    for (int frame = f; frame < f + window; ++frame) {
      for (size_t i = 0; i < rigid.size(); ++i) {
        const int c = actor.rigid_columns[i];
        seen[i] =
            take.Valid(frame, c)
                ? Eigen::Vector3d(actor.units_per_take_unit * take.At(frame, c).cast<double>())
                : Eigen::Vector3d::Constant(NAN);
      }
      const HeadPoseFit fit = FitHeadPose(reference, seen, 1e30);
      if (!fit.ok) continue;
      for (size_t i = 0; i < to.size(); ++i) {
        const int c =
            i < rigid.size() ? actor.rigid_columns[i] : actor.skin_columns[i - rigid.size()];
        if (!take.Valid(frame, c)) continue;
        sum[i] += fit.pose.Invert(actor.units_per_take_unit * take.At(frame, c).cast<double>());
        ++count[i];
      }
    }
    for (size_t i = 0; i < to.size(); ++i) {
      if (count[i] > 0) in_rig[i] = sum[i] / count[i];
    }
  }

  // The personal head through the measured skin markers (their skin points, below their
  // height).
  std::vector<MeasuredSurfacePoint> points;
  std::vector<Eigen::Vector3d> before, seen_at_neutral;
  for (size_t i = 0; i < skin.size(); ++i) {
    const Eigen::Vector3d x = in_rig[rigid.size() + i];
    if (!x.allFinite()) continue;
    points.push_back({skin[i]->vertices, skin[i]->weights,
                      x - skin[i]->height * Normal(*skin[i], rig.rest_normals())});
    before.push_back(from[rigid.size() + i]);
    seen_at_neutral.push_back(x);
  }
  if (points.size() < 4)
    throw Error("neutral frame " + std::to_string(f) + ": " + std::to_string(points.size()) +
                " skin markers seen; fitting the actor's head needs at least 4");
  actor.rms_before_mm = Rms(before, seen_at_neutral) * mm;
  // An actor's face differs from the head by millimetres: centimetres are a take in another
  // unit than it says (or says none), or markers placed elsewhere than the set says.
  if (actor.rms_before_mm > 30.0) {
    throw Error("neutral frame " + std::to_string(f) + ": the markers are " +
                FormatNumber(std::round(actor.rms_before_mm)) +
                " mm (RMS) from the head placed among them, where an actor's face differs by a "
                "few: the take's unit (" +
                (take.meters_per_unit == 0.001  ? std::string("mm")
                 : take.meters_per_unit == 0.01 ? std::string("cm")
                 : take.meters_per_unit == 1.0  ? std::string("m")
                                                : std::string("unknown, taken as mm")) +
                ") or the marker set does not fit it");
  }
  Mesh head;
  if (options.identity && model != nullptr &&
      model->neutral().NumVertices() == rest.NumVertices()) {
    FaceFitOptions fit;
    fit.regularization = options.regularization;
    head = FitPersonalHead(*model, points, fit);
    // The model's neutral carries the kit's parts and landmarks; keep the rig's own.
    Mesh personal = rest;
    personal.positions = head.positions;
    head = std::move(personal);
    actor.identity_fitted = true;
  } else {
    head = rest;
    WarpThroughPoints(points, &head);
  }
  head.meters_per_unit = rest.meters_per_unit;
  actor.rig = std::make_shared<Rig>(Rig::Build(rig.spec(), head));
  const Positions& normals = actor.rig->rest_normals();
  std::vector<Eigen::Vector3d> after;
  for (size_t i = 0; i < skin.size(); ++i) {
    actor.skin_points.push_back({skin[i]->vertices, skin[i]->weights,
                                 (skin[i]->height * Normal(*skin[i], normals)).cast<float>()});
    if (in_rig[rigid.size() + i].allFinite()) after.push_back(OnHead(*skin[i], head, normals));
  }
  actor.rms_after_mm = Rms(after, seen_at_neutral) * mm;
  // Rigid markers: where the actor wears them (lost ones at the marker set's place), then
  // their mean shape over the whole take (generalised Procrustes analysis, Gower 1975): one
  // frame's noise would otherwise tilt every frame's head pose.
  for (size_t i = 0; i < rigid.size(); ++i) {
    actor.rigid_points.push_back(in_rig[i].allFinite() ? in_rig[i]
                                                       : OnHead(*rigid[i], head, normals));
  }
  const std::vector<Eigen::Vector3d> at_neutral = actor.rigid_points;
  std::vector<Eigen::Vector3d> seen_rigid(rigid.size());
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Vector3d> sum(rigid.size(), Eigen::Vector3d::Zero());
    std::vector<int> count(rigid.size(), 0);
    for (int frame = 0; frame < take.NumFrames(); ++frame) {
      for (size_t i = 0; i < rigid.size(); ++i) {
        const int c = actor.rigid_columns[i];
        seen_rigid[i] =
            take.Valid(frame, c)
                ? Eigen::Vector3d(actor.units_per_take_unit * take.At(frame, c).cast<double>())
                : Eigen::Vector3d::Constant(NAN);
      }
      const HeadPoseFit fit = FitHeadPose(actor.rigid_points, seen_rigid, 1e30);
      if (!fit.ok) continue;
      for (size_t i = 0; i < rigid.size(); ++i) {
        if (!seen_rigid[i].allFinite()) continue;
        sum[i] += fit.pose.Invert(seen_rigid[i]);
        ++count[i];
      }
    }
    std::vector<Eigen::Vector3d> mean = actor.rigid_points;
    for (size_t i = 0; i < rigid.size(); ++i) {
      if (count[i] > 0) mean[i] = sum[i] / count[i];
    }
    // Keep the neutral frame's placement of the mean shape (the rig's frame).
    const HeadPoseFit gauge = FitHeadPose(mean, at_neutral, 1e30);
    if (!gauge.ok) break;
    for (size_t i = 0; i < rigid.size(); ++i) actor.rigid_points[i] = gauge.pose.Apply(mean[i]);
  }
  actor.calibrated = true;
  return actor;
}

}  // namespace facies
