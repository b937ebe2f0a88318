#include "facies/rig/rig_spec.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <variant>

#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/json_text.h"

namespace facies {
namespace {

using nlohmann::json;

template <typename Enum, size_t N>
Enum EnumFromString(const std::string& text, const Enum (&values)[N], const std::string& where) {
  std::string known;
  for (Enum value : values) {
    if (text == ToString(value)) return value;
    known += (known.empty() ? "" : ", ") + std::string(ToString(value));
  }
  throw Error(where + ": unknown value '" + text + "' (expected " + known + ")");
}

// Reads fields of one JSON object, naming "<source>: <context>: <field>" in errors.
class Fields {
 public:
  Fields(const json& object, std::string context) : object_(object), context_(std::move(context)) {
    if (!object_.is_object()) throw Error(context_ + ": expected a JSON object");
  }
  std::string Where(const std::string& field) const { return context_ + ": " + field; }
  bool Has(const char* field) const { return object_.contains(field); }

  const json& Get(const char* field) const {
    const auto it = object_.find(field);
    if (it == object_.end()) throw Error(Where(field) + ": missing");
    return *it;
  }
  std::string String(const char* field) const {
    const json& value = Get(field);
    if (!value.is_string()) throw Error(Where(field) + ": expected a string");
    return value.get<std::string>();
  }
  float Number(const char* field, std::optional<float> fallback = std::nullopt) const {
    if (!Has(field) && fallback) return *fallback;
    const json& value = Get(field);
    if (!value.is_number()) throw Error(Where(field) + ": expected a number");
    return value.get<float>();
  }
  Vec3f Vector(const char* field, std::optional<Vec3f> fallback = std::nullopt) const {
    if (!Has(field) && fallback) return *fallback;
    return ToVector(Get(field), Where(field));
  }
  static Vec3f ToVector(const json& value, const std::string& where) {
    if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() ||
        !value[2].is_number()) {
      throw Error(where + ": expected [x, y, z]");
    }
    return Vec3f(value[0].get<float>(), value[1].get<float>(), value[2].get<float>());
  }
  // [a, b], returned as (a, b, 0).
  static Vec3f ToVector2(const json& value, const std::string& where) {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number())
      throw Error(where + ": expected [a, b]");
    return Vec3f(value[0].get<float>(), value[1].get<float>(), 0.0f);
  }
  RigPoint Point(const char* field) const {
    const Fields point(Get(field), Where(field));
    return {point.String("landmark"), point.Vector("offset", Vec3f::Zero())};
  }

 private:
  const json& object_;
  std::string context_;
};

std::vector<std::string> PartNames(const Fields& f) {
  const json& parts = f.Get("parts");
  if (!parts.is_array()) throw Error(f.Where("parts") + ": expected an array of part names");
  std::vector<std::string> out;
  for (const json& part : parts) {
    if (!part.is_string()) throw Error(f.Where("parts") + ": expected an array of part names");
    out.push_back(part.get<std::string>());
  }
  return out;
}

MuscleRegion Region(const Fields& f) {
  return EnumFromString(f.String("region"),
                        {MuscleRegion::kFace, MuscleRegion::kUpperLip, MuscleRegion::kLowerLip},
                        f.Where("region"));
}

// The fields of each muscle kind (muscles/<kind>.h), after those every muscle has.
void ParseKind(const Fields& named, LinearMuscleSpec* out) {
  LinearMuscleSpec& m = *out;
  m.bone = named.Point("bone");
  m.skin = named.Point("skin");
  m.zone_angle_deg = named.Number("zone_angle_deg");
  m.rs = named.Number("rs");
  m.rf = named.Number("rf");
  m.max_pull = named.Number("max_pull");
  m.lee_spring = named.Number("lee_spring", 1.0f);
  if (!(m.zone_angle_deg > 0.0f && m.zone_angle_deg <= 90.0f)) {
    throw Error(named.Where("zone_angle_deg") + ": " + std::to_string(m.zone_angle_deg) +
                " is outside (0, 90] degrees");
  }
  if (!(m.rs > 0.0f)) throw Error(named.Where("rs") + ": must be positive");
  if (!(m.rf > m.rs)) {
    throw Error(named.Where("rf") + ": must be greater than rs (" + std::to_string(m.rs) + ")");
  }
  if (m.bone.landmark == m.skin.landmark && (m.bone.offset - m.skin.offset).norm() < 1e-6f) {
    throw Error(named.Where("skin") +
                ": the muscle has zero length (bone and skin are the same point)");
  }
  if (!(m.lee_spring > 0.0f)) throw Error(named.Where("lee_spring") + ": must be positive");
  if (named.Has("falloff_power")) {
    const Vec3f p = Fields::ToVector2(named.Get("falloff_power"), named.Where("falloff_power"));
    m.angular_power = p.x();
    m.radial_power = p.y();
    if (!(p.x() >= 1.0f && p.x() <= 8.0f && p.y() >= 1.0f && p.y() <= 8.0f)) {
      throw Error(named.Where("falloff_power") +
                  ": expected [angular, radial], each 1 to 8 (1: Waters 1987)");
    }
  }
  m.slide = named.Number("slide", 0.0f);
  if (!(m.slide >= 0.0f && m.slide <= 1.0f))
    throw Error(named.Where("slide") + ": expected 0 to 1");
  m.bulge = named.Number("bulge", 0.0f);
  if (!(std::abs(m.bulge) <= 0.5f))
    throw Error(named.Where("bulge") + ": expected -0.5 to 0.5 face-scale units");
  if (!(std::abs(m.max_pull) <= 1.0f))
    throw Error(named.Where("max_pull") + ": expected -1 to 1 face-scale units");
}

void ParseKind(const Fields& named, SheetMuscleSpec* out) {
  SheetMuscleSpec& m = *out;
  m.bone = named.Point("bone");
  m.skin = named.Point("skin");
  m.semi_a = named.Number("semi_a");
  m.semi_b = named.Number("semi_b");
  m.max_pull = named.Number("max_pull");
  m.slide = named.Number("slide", 0.0f);
  m.bulge = named.Number("bulge", 0.0f);
  if (!(m.semi_a > 0.0f && m.semi_a <= 2.0f))
    throw Error(named.Where("semi_a") + ": expected 0 to 2 face-scale units");
  if (!(m.semi_b > 0.0f && m.semi_b <= 2.0f))
    throw Error(named.Where("semi_b") + ": expected 0 to 2 face-scale units");
  if (!(std::abs(m.max_pull) <= 1.0f))
    throw Error(named.Where("max_pull") + ": expected -1 to 1 face-scale units");
  if (!(m.slide >= 0.0f && m.slide <= 1.0f))
    throw Error(named.Where("slide") + ": expected 0 to 1");
  if (!(std::abs(m.bulge) <= 0.5f))
    throw Error(named.Where("bulge") + ": expected -0.5 to 0.5 face-scale units");
  if (m.bone.landmark == m.skin.landmark && (m.bone.offset - m.skin.offset).norm() < 1e-6f) {
    throw Error(named.Where("skin") +
                ": the muscle has no direction (bone and skin are the same point)");
  }
}

void ParseKind(const Fields& named, RollMuscleSpec* out) {
  RollMuscleSpec& m = *out;
  m.centre = named.Point("centre");
  m.axis_u = named.Vector("axis_u", Vec3f::UnitX());
  m.semi_a = named.Number("semi_a");
  m.semi_b = named.Number("semi_b");
  m.roll_deg = named.Number("roll_deg");
  if (!(m.axis_u.norm() >= 1e-6f) || !m.axis_u.allFinite())
    throw Error(named.Where("axis_u") + ": must be a non-zero direction");
  if (!(m.semi_a > 0.0f && m.semi_a <= 2.0f))
    throw Error(named.Where("semi_a") + ": expected 0 to 2 face-scale units");
  if (!(m.semi_b > 0.0f && m.semi_b <= 2.0f))
    throw Error(named.Where("semi_b") + ": expected 0 to 2 face-scale units");
  if (!(std::abs(m.roll_deg) <= 90.0f))
    throw Error(named.Where("roll_deg") + ": expected -90 to 90 degrees");
}

void ParseKind(const Fields& named, SphincterMuscleSpec* out) {
  SphincterMuscleSpec& m = *out;
  m.centre = named.Point("centre");
  m.axis_u = named.Vector("axis_u", Vec3f::UnitX());
  m.axis_v = named.Vector("axis_v", Vec3f::UnitY());
  m.semi_a = named.Number("semi_a");
  m.semi_b = named.Number("semi_b");
  m.squeeze = named.Number("squeeze", 0.3f);
  m.protrusion = named.Number("protrusion", 0.0f);
  if (!(m.semi_a > 0.0f)) throw Error(named.Where("semi_a") + ": must be positive");
  if (!(m.semi_b > 0.0f)) throw Error(named.Where("semi_b") + ": must be positive");
  if (m.axis_u.norm() < 1e-6f || m.axis_v.norm() < 1e-6f ||
      m.axis_u.cross(m.axis_v).norm() < 1e-6f) {
    throw Error(named.Where("axis_v") + ": axis_u and axis_v must be non-zero and not parallel");
  }
  if (!(m.squeeze >= -1.0f && m.squeeze <= 1.0f))
    throw Error(named.Where("squeeze") + ": expected -1 to 1");
}

MuscleSpec ParseMuscle(const json& object, const std::string& context) {
  const Fields f(object, context);
  MuscleSpec m;
  m.name = f.String("name");
  const Fields named(object, context + " (muscle '" + m.name + "')");
  const std::string type = named.String("type");
  std::optional<MuscleKind> kind = MuscleKindOfType(type);
  if (!kind) {
    throw Error(named.Where("type") + ": unknown value '" + type + "' (expected " +
                MuscleTypeNames() + ")");
  }
  m.kind = std::move(*kind);
  if (named.Has("region")) m.region = Region(named);
  if (named.Has("parts")) m.parts = PartNames(named);
  m.min = named.Number("min", 0.0f);
  m.max = named.Number("max", 1.0f);
  if (!(m.min < m.max)) throw Error(named.Where("min") + ": must be below max");
  std::visit([&](auto& spec) { ParseKind(named, &spec); }, m.kind);
  return m;
}

DirectSpec ParseDirect(const json& object, const std::string& context) {
  const Fields f(object, context);
  DirectSpec d;
  d.name = f.String("name");
  const Fields named(object, context + " (parameter '" + d.name + "')");
  if (named.Has("region")) d.region = Region(named);
  if (named.Has("parts")) d.parts = PartNames(named);
  d.min = named.Number("min", -1.0f);
  d.max = named.Number("max", 1.0f);
  if (!(d.min < d.max)) throw Error(named.Where("min") + ": must be below max");
  d.centre = named.Point("centre");
  d.pivot = named.Has("pivot") ? named.Point("pivot") : d.centre;
  d.radii = named.Vector("radii");
  if (!(d.radii.minCoeff() > 0.0f)) throw Error(named.Where("radii") + ": must be positive");
  d.falloff = named.Number("falloff", 2.0f);
  if (!(d.falloff > 1.0f)) throw Error(named.Where("falloff") + ": must be greater than 1");
  d.translate = named.Vector("translate", Vec3f::Zero());
  d.scale = named.Vector("scale", Vec3f::Zero());
  if (!d.translate.allFinite() || !d.scale.allFinite() ||
      (d.translate.isZero() && d.scale.isZero())) {
    throw Error(named.Where("translate") + ": a direct parameter needs a translate or a scale");
  }
  d.symmetric = object.value("symmetric", false);
  return d;
}

std::vector<std::pair<std::string, ParamConfig>> ParseConfigs(const Fields& root,
                                                              const char* field) {
  std::vector<std::pair<std::string, ParamConfig>> out;
  if (!root.Has(field)) return out;
  const json& configs = root.Get(field);
  if (!configs.is_object())
    throw Error(root.Where(field) + ": expected an object of name: {parameter: value}");
  for (const auto& [name, config] : configs.items()) {
    if (!config.is_object())
      throw Error(root.Where(field) + "." + name + ": expected {parameter: value}");
    ParamConfig params;
    for (const auto& [param, value] : config.items()) {
      if (!value.is_number())
        throw Error(root.Where(field) + "." + name + "." + param + ": expected a number");
      params.emplace_back(param, value.get<float>());
    }
    out.emplace_back(name, std::move(params));
  }
  return out;
}

// An array of muscles or direct parameters, each followed by its right twin when marked
// "mirror"; a name given twice is refused.
template <typename Spec, typename Parse>
std::vector<Spec> ParseMirrored(const Fields& root, const char* field, const std::string& src,
                                const std::string& kind, const std::string& noun, Parse parse) {
  const json& array = root.Get(field);
  if (!array.is_array()) throw Error(root.Where(field) + ": expected an array");
  std::vector<Spec> out;
  for (size_t i = 0; i < array.size(); ++i) {
    const std::string context = src + ": " + field + "[" + std::to_string(i) + "]";
    Spec spec = parse(array[i], context);
    const bool mirror = array[i].value("mirror", false);
    if (mirror && MirrorName(spec.name).empty()) {
      throw Error(context + " (" + kind + " '" + spec.name +
                  "'): mirror: the name has no 'left' or 'right'");
    }
    out.push_back(spec);
    if (mirror) out.push_back(Mirror(spec));
  }
  for (size_t i = 0; i < out.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (out[i].name == out[j].name)
        throw Error(src + ": " + noun + " '" + out[i].name + "' is defined twice");
    }
  }
  return out;
}

}  // namespace

const char* ToString(LinearModel value) { return value == LinearModel::kWaters ? "waters" : "lee"; }
const char* ToString(CombineMode value) {
  return value == CombineMode::kIndependent ? "independent" : "sequential";
}
const char* ToString(MuscleRegion value) {
  switch (value) {
    case MuscleRegion::kFace:
      return "face";
    case MuscleRegion::kUpperLip:
      return "upper_lip";
    case MuscleRegion::kLowerLip:
      return "lower_lip";
  }
  return "face";
}

std::string MirrorName(std::string_view name) {
  std::string out(name);
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"left", "right"}, {"right", "left"}}) {
    if (const size_t at = std::string(name).find(from); at != std::string::npos) {
      out = std::string(name.substr(0, at)) + to + std::string(name.substr(at + from.size()));
      return out;
    }
  }
  return {};
}

RigPoint MirrorPoint(const RigPoint& point) {
  const std::string name = MirrorName(point.landmark);
  return {name.empty() ? point.landmark : name,
          Vec3f(-point.offset.x(), point.offset.y(), point.offset.z())};
}

MuscleSpec Mirror(const MuscleSpec& m) {
  MuscleSpec out = m;
  out.name = MirrorName(m.name);
  out.kind = Mirror(m.kind);
  return out;
}

DirectSpec Mirror(const DirectSpec& d) {
  DirectSpec out = d;
  out.name = MirrorName(d.name);
  out.centre = MirrorPoint(d.centre);
  out.pivot = MirrorPoint(d.pivot);
  out.translate.x() = -d.translate.x();
  return out;
}

RigSpec ParseRigSpec(std::string_view json_text, std::string_view source) {
  const std::string src(source);
  CheckJsonNesting(json_text, src);
  json root = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded()) throw Error(src + ": not valid JSON");
  const Fields f(root, src);
  const json& version = f.Get("facies_rig");
  if (!version.is_number_integer() || version.get<int>() < 1) {
    throw Error(f.Where("facies_rig") + ": expected the rig format's version number");
  }
  if (version.get<int>() > kRigSpecVersion) {
    throw Error(src + ": rig format version " + std::to_string(version.get<int>()) +
                " is newer than this facies reads (" + std::to_string(kRigSpecVersion) + ")");
  }
  RigSpec spec;
  spec.name = f.Has("name") ? f.String("name") : "";
  if (f.Has("face_scale")) {
    const json& scale = f.Get("face_scale");
    if (!scale.is_array() || scale.size() != 2 || !scale[0].is_string() || !scale[1].is_string()) {
      throw Error(f.Where("face_scale") + ": expected [landmark, landmark]");
    }
    spec.scale_from = scale[0].get<std::string>();
    spec.scale_to = scale[1].get<std::string>();
  }
  if (f.Has("linear_model")) {
    spec.linear_model =
        EnumFromString(f.String("linear_model"), {LinearModel::kWaters, LinearModel::kLee},
                       f.Where("linear_model"));
  }
  if (f.Has("combine")) {
    spec.combine =
        EnumFromString(f.String("combine"), {CombineMode::kIndependent, CombineMode::kSequential},
                       f.Where("combine"));
  }
  const Fields jaw(f.Get("jaw"), f.Where("jaw"));
  spec.jaw.pivot_left = jaw.Point("pivot_left");
  spec.jaw.pivot_right = jaw.Point("pivot_right");
  spec.jaw.max_open_deg = jaw.Number("max_open_deg");
  spec.jaw.max_forward = jaw.Number("max_forward");
  spec.jaw.max_side = jaw.Number("max_side");
  if (!(spec.jaw.max_open_deg > 0 && spec.jaw.max_open_deg <= 45)) {
    throw Error(jaw.Where("max_open_deg") + ": expected 0 to 45 degrees");
  }
  // The other stages' reach (optional, each field defaulting to the built-in head's).
  auto angle = [](const Fields& stage, const char* field, float fallback) {
    const float value = stage.Number(field, fallback);
    if (!(value > 0.0f && value <= 90.0f))
      throw Error(stage.Where(field) + ": expected 0 to 90 degrees");
    return value;
  };
  if (f.Has("tongue")) {
    const Fields tongue(f.Get("tongue"), f.Where("tongue"));
    spec.tongue.max_out = tongue.Number("max_out", spec.tongue.max_out);
    if (!(spec.tongue.max_out > 0.0f && spec.tongue.max_out <= 1.0f))
      throw Error(tongue.Where("max_out") + ": expected 0 to 1 face-scale units");
  }
  if (f.Has("eyes")) {
    const Fields eyes(f.Get("eyes"), f.Where("eyes"));
    spec.eyes.max_yaw_deg = angle(eyes, "max_yaw_deg", spec.eyes.max_yaw_deg);
    spec.eyes.max_pitch_deg = angle(eyes, "max_pitch_deg", spec.eyes.max_pitch_deg);
    spec.eyes.max_wide_deg = angle(eyes, "max_wide_deg", spec.eyes.max_wide_deg);
  }
  if (f.Has("head")) {
    const Fields head(f.Get("head"), f.Where("head"));
    spec.head.max_yaw_deg = angle(head, "max_yaw_deg", spec.head.max_yaw_deg);
    spec.head.max_pitch_deg = angle(head, "max_pitch_deg", spec.head.max_pitch_deg);
    spec.head.max_roll_deg = angle(head, "max_roll_deg", spec.head.max_roll_deg);
  }
  spec.muscles = ParseMirrored<MuscleSpec>(f, "muscles", src, "muscle", "muscle", ParseMuscle);
  if (f.Has("direct")) {
    spec.direct =
        ParseMirrored<DirectSpec>(f, "direct", src, "parameter", "direct parameter", ParseDirect);
  }
  spec.action_units = ParseConfigs(f, "action_units");
  spec.arkit = ParseConfigs(f, "arkit");
  spec.visemes = ParseConfigs(f, "visemes");
  if (f.Has("groups")) {
    const json& groups = f.Get("groups");
    if (!groups.is_object()) throw Error(f.Where("groups") + ": expected {name: [parameter, ...]}");
    for (const auto& [name, members] : groups.items()) {
      if (!members.is_array())
        throw Error(f.Where("groups") + "." + name + ": expected an array of parameter names");
      std::vector<std::string> params;
      for (const json& member : members) {
        if (!member.is_string())
          throw Error(f.Where("groups") + "." + name + ": expected parameter names");
        params.push_back(member.get<std::string>());
      }
      spec.groups.emplace_back(name, std::move(params));
    }
  }
  return spec;
}

RigSpec ReadRigSpec(const std::filesystem::path& path) {
  return ParseRigSpec(ReadFileToString(path), path.string());
}

namespace {

using ordered = nlohmann::ordered_json;

// The shortest decimal that reads back to the same float, as a JSON number.
ordered Number(float value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof(text), value).ptr;
  return std::stod(std::string(text, end));
}
ordered Vector(const Vec3f& v) { return {Number(v.x()), Number(v.y()), Number(v.z())}; }
ordered Point(const RigPoint& point) {
  ordered out = {{"landmark", point.landmark}};
  if (!point.offset.isZero()) out["offset"] = Vector(point.offset);
  return out;
}
ordered Common(const std::string& name, MuscleRegion region, const std::vector<std::string>& parts,
               float min, float max, float default_min) {
  ordered out = {{"name", name}};
  if (region != MuscleRegion::kFace) out["region"] = ToString(region);
  if (parts != std::vector<std::string>{"face"}) out["parts"] = parts;
  if (min != default_min) out["min"] = Number(min);
  if (max != 1.0f) out["max"] = Number(max);
  return out;
}

// The fields of each muscle kind, after "type".
void KindJson(const LinearMuscleSpec& m, ordered* out) {
  (*out)["bone"] = Point(m.bone);
  (*out)["skin"] = Point(m.skin);
  (*out)["zone_angle_deg"] = Number(m.zone_angle_deg);
  (*out)["rs"] = Number(m.rs);
  (*out)["rf"] = Number(m.rf);
  (*out)["max_pull"] = Number(m.max_pull);
  if (m.lee_spring != 1.0f) (*out)["lee_spring"] = Number(m.lee_spring);
  (*out)["falloff_power"] = {Number(m.angular_power), Number(m.radial_power)};
  if (m.slide != 0.0f) (*out)["slide"] = Number(m.slide);
  if (m.bulge != 0.0f) (*out)["bulge"] = Number(m.bulge);
}

void KindJson(const SheetMuscleSpec& m, ordered* out) {
  (*out)["bone"] = Point(m.bone);
  (*out)["skin"] = Point(m.skin);
  (*out)["semi_a"] = Number(m.semi_a);
  (*out)["semi_b"] = Number(m.semi_b);
  (*out)["max_pull"] = Number(m.max_pull);
  if (m.slide != 0.0f) (*out)["slide"] = Number(m.slide);
  if (m.bulge != 0.0f) (*out)["bulge"] = Number(m.bulge);
}

void KindJson(const RollMuscleSpec& m, ordered* out) {
  (*out)["centre"] = Point(m.centre);
  (*out)["axis_u"] = Vector(m.axis_u);
  (*out)["semi_a"] = Number(m.semi_a);
  (*out)["semi_b"] = Number(m.semi_b);
  (*out)["roll_deg"] = Number(m.roll_deg);
}

void KindJson(const SphincterMuscleSpec& m, ordered* out) {
  (*out)["centre"] = Point(m.centre);
  (*out)["axis_u"] = Vector(m.axis_u);
  (*out)["axis_v"] = Vector(m.axis_v);
  (*out)["semi_a"] = Number(m.semi_a);
  (*out)["semi_b"] = Number(m.semi_b);
  (*out)["squeeze"] = Number(m.squeeze);
  (*out)["protrusion"] = Number(m.protrusion);
}

ordered MuscleJson(const MuscleSpec& m) {
  ordered out = Common(m.name, m.region, m.parts, m.min, m.max, 0.0f);
  out["type"] = m.type();
  std::visit([&](const auto& kind) { KindJson(kind, &out); }, m.kind);
  return out;
}

ordered DirectJson(const DirectSpec& d) {
  ordered out = Common(d.name, d.region, d.parts, d.min, d.max, -1.0f);
  out["centre"] = Point(d.centre);
  if (!(d.pivot == d.centre)) out["pivot"] = Point(d.pivot);
  out["radii"] = Vector(d.radii);
  out["falloff"] = Number(d.falloff);
  if (!d.translate.isZero()) out["translate"] = Vector(d.translate);
  if (!d.scale.isZero()) out["scale"] = Vector(d.scale);
  if (d.symmetric) out["symmetric"] = true;
  return out;
}

// Each spec, its exact mirror twin folded into "mirror": true.
template <typename Spec, typename ToJson>
ordered Mirrored(const std::vector<Spec>& specs, ToJson to_json) {
  ordered out = ordered::array();
  for (size_t i = 0; i < specs.size(); ++i) {
    ordered item = to_json(specs[i]);
    if (i + 1 < specs.size() && !MirrorName(specs[i].name).empty() &&
        specs[i + 1] == Mirror(specs[i])) {
      item["mirror"] = true;
      ++i;
    }
    out.push_back(item);
  }
  return out;
}

ordered Configs(const std::vector<std::pair<std::string, ParamConfig>>& configs) {
  ordered out = ordered::object();
  for (const auto& [name, config] : configs) {
    ordered params = ordered::object();
    for (const auto& [param, value] : config) params[param] = Number(value);
    out[name] = params;
  }
  return out;
}

}  // namespace

std::string FormatRigSpec(const RigSpec& spec) {
  ordered root = {{"facies_rig", kRigSpecVersion}};
  if (!spec.name.empty()) root["name"] = spec.name;
  root["face_scale"] = {spec.scale_from, spec.scale_to};
  root["linear_model"] = ToString(spec.linear_model);
  root["combine"] = ToString(spec.combine);
  root["jaw"] = {{"pivot_left", Point(spec.jaw.pivot_left)},
                 {"pivot_right", Point(spec.jaw.pivot_right)},
                 {"max_open_deg", Number(spec.jaw.max_open_deg)},
                 {"max_forward", Number(spec.jaw.max_forward)},
                 {"max_side", Number(spec.jaw.max_side)}};
  // The other stages' reach only where it is not the default (older files read the same).
  if (!(spec.tongue == TongueSpec{})) root["tongue"] = {{"max_out", Number(spec.tongue.max_out)}};
  if (!(spec.eyes == EyesSpec{})) {
    root["eyes"] = {{"max_yaw_deg", Number(spec.eyes.max_yaw_deg)},
                    {"max_pitch_deg", Number(spec.eyes.max_pitch_deg)},
                    {"max_wide_deg", Number(spec.eyes.max_wide_deg)}};
  }
  if (!(spec.head == HeadSpec{})) {
    root["head"] = {{"max_yaw_deg", Number(spec.head.max_yaw_deg)},
                    {"max_pitch_deg", Number(spec.head.max_pitch_deg)},
                    {"max_roll_deg", Number(spec.head.max_roll_deg)}};
  }
  root["muscles"] = Mirrored(spec.muscles, MuscleJson);
  if (!spec.direct.empty()) root["direct"] = Mirrored(spec.direct, DirectJson);
  root["action_units"] = Configs(spec.action_units);
  root["arkit"] = Configs(spec.arkit);
  root["visemes"] = Configs(spec.visemes);
  ordered groups = ordered::object();
  for (const auto& [name, members] : spec.groups) groups[name] = members;
  root["groups"] = groups;
  return root.dump(1) + "\n";
}

RigSpec DefaultRigSpec() { return ReadRigSpec(DataDir() / "rigs" / "ict_default.json"); }

}  // namespace facies
