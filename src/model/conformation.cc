#include "facies/model/conformation.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "facies/core/error.h"
#include "facies/core/names.h"

namespace facies {
namespace {

using Vec3d = Eigen::Vector3d;

Vec3d At(const Mesh& head, const char* landmark) {
  return head.positions.row(head.GetLandmark(landmark).vertex).cast<double>().transpose();
}

// The landmarks a parameter is written against, resolved on one head.
struct Frame {
  double scale = 1.0;  // inter-ocular distance
  Vec3d centre;        // between the eyes, on the midline
  Vec3d nose_top, nose_tip, nose_base, chin, mouth, upper_lip, lower_lip;
  Vec3d eye[2], ear[2], brow;
  double jaw_y = 0.0;  // height of the jaw's corners
};

Frame FrameOf(const Mesh& head) {
  Frame f;
  const Vec3d right_eye =
      0.5 * (At(head, "right_eye_outer_corner") + At(head, "right_eye_inner_corner"));
  const Vec3d left_eye =
      0.5 * (At(head, "left_eye_outer_corner") + At(head, "left_eye_inner_corner"));
  f.scale = (At(head, "left_eye_outer_corner") - At(head, "right_eye_outer_corner")).norm();
  f.centre = 0.5 * (left_eye + right_eye);
  f.eye[0] = left_eye;
  f.eye[1] = right_eye;
  f.nose_top = At(head, "nose_bridge_top");
  f.nose_tip = At(head, "nose_tip");
  f.nose_base = At(head, "nose_base");
  f.chin = At(head, "chin");
  f.mouth = 0.5 * (At(head, "left_mouth_corner") + At(head, "right_mouth_corner"));
  f.upper_lip = At(head, "upper_lip_outer_center");
  f.lower_lip = At(head, "lower_lip_outer_center");
  f.brow = 0.5 * (At(head, "left_brow_center") + At(head, "right_brow_center"));
  // The ears sit above the jaw's first landmark, a little behind it.
  f.ear[0] = At(head, "jaw_left_0") + f.scale * Vec3d(0.05, 0.12, -0.15);
  f.ear[1] = At(head, "jaw_right_0") + f.scale * Vec3d(-0.05, 0.12, -0.15);
  f.jaw_y = 0.5 * (At(head, "jaw_left_4").y() + At(head, "jaw_right_4").y());
  return f;
}

double Smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// 1 within `inner` of the centre (ellipsoidal radii), fading to 0 at `outer` times them.
double Blob(const Vec3d& p, const Vec3d& centre, const Vec3d& radii, double outer = 2.0) {
  const double d = (p - centre).cwiseQuotient(radii).norm();
  return 1.0 - Smoothstep((d - 1.0) / (outer - 1.0));
}

struct Definition {
  ConformationParam param;
  // The region's weight at a point, and the transformed point at a value.
  std::function<double(const Frame&, const Vec3d&)> weight;
  std::function<Vec3d(const Frame&, const Vec3d&, double)> move;
};

Vec3d ScaleAbout(const Vec3d& p, const Vec3d& pivot, const Vec3d& factors) {
  return pivot + (p - pivot).cwiseProduct(factors);
}

const std::vector<Definition>& Definitions() {
  static const std::vector<Definition> table = [] {
    std::vector<Definition> d;
    auto scale = [](const char* name, float lo, float hi, const char* text, auto weight, auto pivot,
                    const Vec3d& axes) {
      return Definition{
          {name, lo, hi, 1.0f, text}, weight, [=](const Frame& f, const Vec3d& p, double s) {
            const Vec3d factors = Vec3d::Ones() + (s - 1.0) * axes;
            return ScaleAbout(p, pivot(f, p), factors);
          }};
    };
    auto offset = [](const char* name, float lo, float hi, const char* text, auto weight,
                     auto direction) {
      return Definition{
          {name, lo, hi, 0.0f, text}, weight, [=](const Frame& f, const Vec3d& p, double t) {
            return Vec3d(p + t * f.scale * direction(f, p));
          }};
    };
    const Vec3d x = Vec3d::UnitX(), y = Vec3d::UnitY(), z = Vec3d::UnitZ();
    auto all = [](const Frame&, const Vec3d&) { return 1.0; };
    auto midline = [](const Frame& f, const Vec3d& p) { return Vec3d(f.centre.x(), p.y(), p.z()); };
    // The face: everything in front of the ears, fading over the cheeks.
    auto face = [](const Frame& f, const Vec3d& p) {
      return Smoothstep((p.z() - (f.centre.z() - 0.9 * f.scale)) / (0.4 * f.scale));
    };
    d.push_back(scale(
        "scale", 0.85f, 1.15f, "overall size", all,
        [](const Frame& f, const Vec3d&) { return f.centre; }, Vec3d::Ones()));
    d.push_back(scale("face_width", 0.9f, 1.12f, "width of the face", face, midline, x));
    d.push_back(scale(
        "face_height", 0.92f, 1.08f, "height of the face below the eyes",
        [](const Frame& f, const Vec3d& p) {
          return Smoothstep((f.centre.y() - p.y()) / (0.3 * f.scale)) *
                 Smoothstep((p.z() - (f.centre.z() - 0.9 * f.scale)) / (0.4 * f.scale));
        },
        [](const Frame& f, const Vec3d& p) { return Vec3d(p.x(), f.centre.y(), p.z()); }, y));
    d.push_back(offset(
        "forehead_height", -0.15f, 0.15f, "height of the forehead above the brows",
        [](const Frame& f, const Vec3d& p) {
          return Smoothstep((p.y() - f.brow.y()) / (0.5 * f.scale)) *
                 Smoothstep((p.z() - (f.centre.z() - 0.6 * f.scale)) / (0.4 * f.scale));
        },
        [y](const Frame&, const Vec3d&) { return y; }));
    d.push_back(scale(
        "jaw_width", 0.88f, 1.15f, "width of the jaw",
        [](const Frame& f, const Vec3d& p) {
          // From a little above the mouth (the jaw's angle) down.
          return Smoothstep((f.mouth.y() + 0.15 * f.scale - p.y()) / (0.3 * f.scale)) *
                 Smoothstep((p.y() - (f.chin.y() - 0.6 * f.scale)) / (0.3 * f.scale));
        },
        midline, x));
    d.push_back(scale(
        "chin_size", 0.85f, 1.2f, "size of the chin",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, f.chin + f.scale * Vec3d(0, 0.2, -0.1), f.scale * Vec3d(0.3, 0.25, 0.3));
        },
        [](const Frame& f, const Vec3d&) { return Vec3d(f.chin + f.scale * Vec3d(0, 0.2, -0.2)); },
        Vec3d::Ones()));
    d.push_back(offset(
        "chin_projection", -0.08f, 0.08f, "chin forward or back",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, f.chin + f.scale * Vec3d(0, 0.15, -0.05),
                      f.scale * Vec3d(0.35, 0.25, 0.35));
        },
        [z](const Frame&, const Vec3d&) { return z; }));
    d.push_back(offset(
        "cheekbones", -0.04f, 0.05f, "prominence of the cheekbones",
        [](const Frame& f, const Vec3d& p) {
          const Vec3d left = f.eye[0] + f.scale * Vec3d(0.15, -0.3, -0.1);
          const Vec3d right = f.eye[1] + f.scale * Vec3d(-0.15, -0.3, -0.1);
          const Vec3d r = f.scale * Vec3d(0.25, 0.17, 0.28);
          return std::max(Blob(p, left, r, 2.4), Blob(p, right, r, 2.4));
        },
        [](const Frame& f, const Vec3d& p) {
          return Vec3d(p.x() > f.centre.x() ? 0.8 : -0.8, 0.0, 0.6).normalized();
        }));
    auto nose = [](const Frame& f, const Vec3d& p) {
      // Fading out above the upper lip, so that the lip stays where it is.
      const Vec3d c = 0.5 * (f.nose_top + f.nose_base) + f.scale * Vec3d(0, 0.04, 0.05);
      return Blob(p, c, f.scale * Vec3d(0.25, 0.34, 0.3), 1.35);
    };
    d.push_back(scale(
        "nose_length", 0.85f, 1.15f, "length of the nose", nose,
        [](const Frame& f, const Vec3d&) { return f.nose_top; }, y));
    d.push_back(scale("nose_width", 0.85f, 1.25f, "width of the nose", nose, midline, x));
    d.push_back(offset(
        "nose_bridge", -0.05f, 0.06f, "height of the nose bridge",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, 0.5 * (f.nose_top + f.nose_tip), f.scale * Vec3d(0.12, 0.2, 0.2), 1.8);
        },
        [z](const Frame&, const Vec3d&) { return z; }));
    d.push_back(offset(
        "nose_tip", -0.06f, 0.06f, "projection of the nose tip",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, f.nose_tip, f.scale * Vec3d(0.12, 0.12, 0.15), 1.8);
        },
        [z](const Frame&, const Vec3d&) { return z; }));
    // The eyes move with their balls, lids and lashes (all within the inner radius).
    auto eyes = [](const Frame& f, const Vec3d& p) {
      const Vec3d r = f.scale * Vec3d(0.2, 0.15, 0.3);
      return std::max(Blob(p, f.eye[0] + f.scale * Vec3d(0, 0, -0.1), r, 1.6),
                      Blob(p, f.eye[1] + f.scale * Vec3d(0, 0, -0.1), r, 1.6));
    };
    d.push_back(offset(
        "eye_separation", -0.05f, 0.05f, "distance between the eyes", eyes,
        [x](const Frame& f, const Vec3d& p) { return Vec3d(p.x() > f.centre.x() ? x : -x); }));
    d.push_back(scale(
        "eye_size", 0.88f, 1.12f, "size of the eyes", eyes,
        [](const Frame& f, const Vec3d& p) {
          return Vec3d((p.x() > f.centre.x() ? f.eye[0] : f.eye[1]) + f.scale * Vec3d(0, 0, -0.12));
        },
        Vec3d::Ones()));
    auto mouth = [](const Frame& f, const Vec3d& p) {
      return Blob(p, f.mouth, f.scale * Vec3d(0.35, 0.18, 0.3), 1.7);
    };
    d.push_back(scale("mouth_width", 0.85f, 1.2f, "width of the mouth", mouth, midline, x));
    d.push_back(scale(
        "upper_lip", 0.75f, 1.35f, "thickness of the upper lip",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, 0.5 * (f.upper_lip + f.mouth), f.scale * Vec3d(0.3, 0.07, 0.2), 1.8);
        },
        [](const Frame& f, const Vec3d& p) { return Vec3d(p.x(), f.mouth.y(), p.z()); }, y));
    d.push_back(scale(
        "lower_lip", 0.75f, 1.35f, "thickness of the lower lip",
        [](const Frame& f, const Vec3d& p) {
          return Blob(p, 0.5 * (f.lower_lip + f.mouth), f.scale * Vec3d(0.3, 0.07, 0.2), 1.8);
        },
        [](const Frame& f, const Vec3d& p) { return Vec3d(p.x(), f.mouth.y(), p.z()); }, y));
    d.push_back(scale(
        "ear_size", 0.85f, 1.2f, "size of the ears",
        [](const Frame& f, const Vec3d& p) {
          const Vec3d r = f.scale * Vec3d(0.15, 0.4, 0.3);
          return std::max(Blob(p, f.ear[0] + f.scale * Vec3d(0.12, 0, 0), r, 1.5),
                          Blob(p, f.ear[1] + f.scale * Vec3d(-0.12, 0, 0), r, 1.5));
        },
        [](const Frame& f, const Vec3d& p) { return p.x() > f.centre.x() ? f.ear[0] : f.ear[1]; },
        Vec3d::Ones()));
    d.push_back(scale(
        "neck", 0.88f, 1.15f, "thickness of the neck",
        [](const Frame& f, const Vec3d& p) {
          return Smoothstep((f.chin.y() - 0.2 * f.scale - p.y()) / (0.5 * f.scale));
        },
        [](const Frame& f, const Vec3d& p) {
          return Vec3d(f.centre.x(), p.y(), f.chin.z() - 1.1 * f.scale);
        },
        Vec3d(1, 0, 1)));
    return d;
  }();
  return table;
}

const Definition& Find(std::string_view name) {
  std::vector<std::string> names;
  for (const Definition& d : Definitions()) {
    if (d.param.name == name) return d;
    names.push_back(d.param.name);
  }
  throw Error(UnknownNameMessage("conformation parameter", name, names) +
              " (facies head --list-params)");
}

}  // namespace

const std::vector<ConformationParam>& ConformationParams() {
  static const std::vector<ConformationParam> params = [] {
    std::vector<ConformationParam> out;
    for (const Definition& d : Definitions()) out.push_back(d.param);
    return out;
  }();
  return params;
}

std::vector<float> ConformationRegion(const Mesh& head, std::string_view name) {
  const Definition& d = Find(name);
  const Frame frame = FrameOf(head);
  std::vector<float> out(head.NumVertices());
  for (int v = 0; v < head.NumVertices(); ++v)
    out[v] = static_cast<float>(d.weight(frame, head.positions.row(v).cast<double>().transpose()));
  return out;
}

Mesh ApplyConformation(const Mesh& head, const std::vector<std::pair<std::string, float>>& values) {
  Mesh out = head;
  for (const auto& [name, value] : values) {
    const Definition& d = Find(name);
    if (!(value >= d.param.min && value <= d.param.max)) {
      throw Error("conformation parameter '" + name + "': " + std::to_string(value) +
                  " is outside " + std::to_string(d.param.min) + " .. " +
                  std::to_string(d.param.max));
    }
    if (value == d.param.neutral) continue;  // exactly the head as it is
    const Frame frame = FrameOf(out);
    for (int v = 0; v < out.NumVertices(); ++v) {
      const Vec3d p = out.positions.row(v).cast<double>().transpose();
      const double w = d.weight(frame, p);
      if (w <= 0.0) continue;
      out.positions.row(v) = (p + w * (d.move(frame, p, value) - p)).cast<float>().transpose();
    }
  }
  return out;
}

}  // namespace facies
