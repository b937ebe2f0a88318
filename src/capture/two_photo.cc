#include "facies/capture/two_photo.h"

#include <cmath>

#include "facies/core/error.h"
#include "facies/core/names.h"

namespace facies {

TwoPhotoResult TwoPhotoReconstruct(const std::vector<TwoPhotoPoint>& points) {
  if (points.size() < 2)
    throw Error("the two-photo method needs at least 2 points seen in both photos");
  // The side photo's heights map to the front's by y_front = a * y_side + b (least squares).
  double sy = 0, sf = 0, syy = 0, syf = 0;
  const double n = static_cast<double>(points.size());
  for (const TwoPhotoPoint& p : points) {
    if (!p.front.allFinite() || !p.side.allFinite())
      throw Error("point '" + p.name + "': not a finite pixel");
    sy += p.side.y();
    sf += p.front.y();
    syy += p.side.y() * p.side.y();
    syf += p.side.y() * p.front.y();
  }
  const double variance = syy - sy * sy / n;
  if (variance <= 1e-9 * std::max(1.0, syy))
    throw Error("the points have no spread in height: the photos' scales cannot be matched");
  const double a = (syf - sy * sf / n) / variance;
  const double b = (sf - a * sy) / n;
  if (!(a > 0)) throw Error("the side photo is upside down relative to the front one");
  TwoPhotoResult out;
  out.side_scale = a;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double sum = 0.0;
  for (const TwoPhotoPoint& p : points) {
    const double y_side = a * p.side.y() + b;
    sum += (y_side - p.front.y()) * (y_side - p.front.y());
    // Image y runs down; the head frame's y runs up. The front photo shows the subject's left
    // on the image's right.
    const Eigen::Vector3d x(p.front.x(), -0.5 * (p.front.y() + y_side), a * p.side.x());
    out.points.push_back(x);
    centroid += x;
  }
  centroid /= n;
  for (Eigen::Vector3d& x : out.points) x -= centroid;
  out.y_rms = std::sqrt(sum / n);
  return out;
}

std::vector<TwoPhotoPoint> TwoPhotoPoints(const CaptureProject& project, std::string_view front,
                                          std::string_view side) {
  const CapturePhoto* front_photo = nullptr;
  const CapturePhoto* side_photo = nullptr;
  std::vector<std::string> names;
  for (const CapturePhoto& photo : project.photos) {
    names.push_back(photo.name);
    if (photo.name == front) front_photo = &photo;
    if (photo.name == side) side_photo = &photo;
  }
  if (front_photo == nullptr) throw Error(UnknownNameMessage("photo", front, names));
  if (side_photo == nullptr) throw Error(UnknownNameMessage("photo", side, names));
  std::vector<TwoPhotoPoint> points;
  for (const auto& [name, pixel] : front_photo->pixels) {
    const auto it = side_photo->pixels.find(name);
    if (it != side_photo->pixels.end()) points.push_back({name, pixel, it->second});
  }
  return points;
}

}  // namespace facies
