#include "facies/rig/rig_spec.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <variant>

#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "facies_internal/json_fields.h"

namespace facies {
namespace {

using internal::Field;
using internal::Range;

// One of an enum's values by its ToString name.
template <typename Enum, size_t N>
Enum EnumOf(const Field& field, const Enum (&values)[N]) {
  std::string known;
  for (Enum value : values) {
    if (field.IsString() && field.json().get_ref<const std::string&>() == ToString(value))
      return value;
    known += (known.empty() ? "" : ", ") + std::string(ToString(value));
  }
  field.Expected("one of " + known);
}

Vec3f Vector(const Field& f, const char* key, std::optional<Vec3f> fallback = std::nullopt) {
  if (!f.Has(key) && fallback) return *fallback;
  return f.Get(key, "[x, y, z]").AsVec3f("[x, y, z]");
}

RigPoint Point(const Field& f, const char* key) {
  const char* what = "{\"landmark\": name, \"offset\": [x, y, z]}";
  const Field point = f.Get(key, what);
  point.Object(what);
  return {point.String("landmark", std::nullopt, "a landmark name"),
          Vector(point, "offset", Vec3f::Zero())};
}

std::vector<std::string> PartNames(const Field& f) {
  return f.Get("parts").AsStrings("an array of part names");
}

MuscleRegion Region(const Field& f) {
  return EnumOf(f.Get("region"),
                {MuscleRegion::kFace, MuscleRegion::kUpperLip, MuscleRegion::kLowerLip});
}

const Range kPull = Range::Closed(-1.0, 1.0);         // max_pull, face-scale units
const Range kSlide = Range::Closed(0.0, 1.0);         // the share of the pull's normal part removed
const Range kBulge = Range::Closed(-0.5, 0.5);        // face-scale units
const Range kSemiAxis = Range::OpenClosed(0.0, 2.0);  // face-scale units
constexpr const char* kUnits = "face-scale units";

// The fields of each muscle kind (muscles/<kind>.h), after those every muscle has.
void ParseKind(const Field& named, LinearMuscleSpec* out) {
  LinearMuscleSpec& m = *out;
  m.bone = Point(named, "bone");
  m.skin = Point(named, "skin");
  m.zone_angle_deg = named.Float("zone_angle_deg", Range::OpenClosed(0.0, 90.0), {}, "degrees");
  m.rs = named.Float("rs", Range::Above(0.0), {}, kUnits);
  m.rf = named.Float("rf", Range::Any(), {}, kUnits);
  m.max_pull = named.Float("max_pull", kPull, {}, kUnits);
  m.lee_spring = named.Float("lee_spring", Range::Above(0.0), 1.0f);
  if (!(m.rf > m.rs)) named.FailAt("rf", "must be greater than rs (" + std::to_string(m.rs) + ")");
  if (m.bone.landmark == m.skin.landmark && (m.bone.offset - m.skin.offset).norm() < 1e-6f)
    named.FailAt("skin", "the muscle has zero length (bone and skin are the same point)");
  if (const auto power = named.Find("falloff_power")) {
    const std::vector<Field> p =
        power->Elements("[angular, radial], each 1 to 8 (1: Waters 1987)", 2);
    m.angular_power = p[0].AsFloat(Range::Closed(1.0, 8.0));
    m.radial_power = p[1].AsFloat(Range::Closed(1.0, 8.0));
  }
  m.slide = named.Float("slide", kSlide, 0.0f);
  m.bulge = named.Float("bulge", kBulge, 0.0f, kUnits);
}

void ParseKind(const Field& named, SheetMuscleSpec* out) {
  SheetMuscleSpec& m = *out;
  m.bone = Point(named, "bone");
  m.skin = Point(named, "skin");
  m.semi_a = named.Float("semi_a", kSemiAxis, {}, kUnits);
  m.semi_b = named.Float("semi_b", kSemiAxis, {}, kUnits);
  m.max_pull = named.Float("max_pull", kPull, {}, kUnits);
  m.slide = named.Float("slide", kSlide, 0.0f);
  m.bulge = named.Float("bulge", kBulge, 0.0f, kUnits);
  if (m.bone.landmark == m.skin.landmark && (m.bone.offset - m.skin.offset).norm() < 1e-6f)
    named.FailAt("skin", "the muscle has no direction (bone and skin are the same point)");
}

void ParseKind(const Field& named, RollMuscleSpec* out) {
  RollMuscleSpec& m = *out;
  m.centre = Point(named, "centre");
  m.axis_u = Vector(named, "axis_u", Vec3f::UnitX());
  m.semi_a = named.Float("semi_a", kSemiAxis, {}, kUnits);
  m.semi_b = named.Float("semi_b", kSemiAxis, {}, kUnits);
  m.roll_deg = named.Float("roll_deg", Range::Closed(-90.0, 90.0), {}, "degrees");
  if (!(m.axis_u.norm() >= 1e-6f)) named.FailAt("axis_u", "must be a non-zero direction");
}

void ParseKind(const Field& named, SphincterMuscleSpec* out) {
  SphincterMuscleSpec& m = *out;
  m.centre = Point(named, "centre");
  m.axis_u = Vector(named, "axis_u", Vec3f::UnitX());
  m.axis_v = Vector(named, "axis_v", Vec3f::UnitY());
  m.semi_a = named.Float("semi_a", Range::Above(0.0), {}, kUnits);
  m.semi_b = named.Float("semi_b", Range::Above(0.0), {}, kUnits);
  m.squeeze = named.Float("squeeze", Range::Closed(-1.0, 1.0), 0.3f);
  m.protrusion = named.Float("protrusion", Range::Any(), 0.0f);
  if (m.axis_u.norm() < 1e-6f || m.axis_v.norm() < 1e-6f ||
      m.axis_u.cross(m.axis_v).norm() < 1e-6f) {
    named.FailAt("axis_v", "axis_u and axis_v must be non-zero and not parallel");
  }
}

MuscleSpec ParseMuscle(const Field& f) {
  f.Object();
  MuscleSpec m;
  m.name = f.String("name");
  const Field named = f.Noted("muscle '" + Excerpt(m.name) + "'");
  const Field type = named.Get("type", "a muscle type");
  std::optional<MuscleKind> kind =
      type.IsString() ? MuscleKindOfType(type.json().get_ref<const std::string&>()) : std::nullopt;
  if (!kind) type.Expected("one of " + MuscleTypeNames());
  m.kind = std::move(*kind);
  if (named.Has("region")) m.region = Region(named);
  if (named.Has("parts")) m.parts = PartNames(named);
  m.min = named.Float("min", Range::Any(), 0.0f);
  m.max = named.Float("max", Range::Any(), 1.0f);
  if (!(m.min < m.max)) named.FailAt("min", "must be below max");
  if (const auto driven = named.Find("driven_by")) {
    for (const auto& [driver, weight] : driven->Members("{muscle: weight}"))
      m.driven_by.emplace_back(driver, weight.AsFloat());
  }
  std::visit([&](auto& spec) { ParseKind(named, &spec); }, m.kind);
  return m;
}

DirectSpec ParseDirect(const Field& f) {
  f.Object();
  DirectSpec d;
  d.name = f.String("name");
  const Field named = f.Noted("parameter '" + Excerpt(d.name) + "'");
  if (named.Has("region")) d.region = Region(named);
  if (named.Has("parts")) d.parts = PartNames(named);
  d.min = named.Float("min", Range::Any(), -1.0f);
  d.max = named.Float("max", Range::Any(), 1.0f);
  if (!(d.min < d.max)) named.FailAt("min", "must be below max");
  d.centre = Point(named, "centre");
  d.pivot = named.Has("pivot") ? Point(named, "pivot") : d.centre;
  d.radii = Vector(named, "radii");
  if (!(d.radii.minCoeff() > 0.0f)) named.FailAt("radii", "must be positive");
  d.falloff = named.Float("falloff", Range::Above(1.0), 2.0f);
  d.translate = Vector(named, "translate", Vec3f::Zero());
  d.scale = Vector(named, "scale", Vec3f::Zero());
  if (d.translate.isZero() && d.scale.isZero())
    named.FailAt("translate", "a direct parameter needs a translate or a scale");
  d.symmetric = named.Bool("symmetric", false);
  return d;
}

std::vector<std::pair<std::string, ParamConfig>> ParseConfigs(const Field& root, const char* key) {
  std::vector<std::pair<std::string, ParamConfig>> out;
  const std::optional<Field> configs = root.Find(key);
  if (!configs) return out;
  for (const auto& [name, config] : configs->Members("an object of name: {parameter: value}")) {
    ParamConfig params;
    for (const auto& [param, value] : config.Members("{parameter: value}"))
      params.emplace_back(param, value.AsFloat());
    out.emplace_back(name, std::move(params));
  }
  return out;
}

// An array of muscles or direct parameters, each followed by its right twin when marked
// "mirror"; a name given twice is refused.
template <typename Spec, typename Parse>
std::vector<Spec> ParseMirrored(const Field& root, const char* key, const std::string& kind,
                                const std::string& noun, Parse parse) {
  std::vector<Spec> out;
  for (const Field& item : root.Get(key, "an array").Elements()) {
    Spec spec = parse(item);
    const Field named = item.Noted(kind + " '" + Excerpt(spec.name) + "'");
    const bool mirror = named.Bool("mirror", false);
    if (mirror && MirrorName(spec.name).empty())
      named.FailAt("mirror", "the name has no 'left' or 'right'");
    out.push_back(spec);
    if (mirror) out.push_back(Mirror(spec));
  }
  for (size_t i = 0; i < out.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (out[i].name == out[j].name)
        throw Error(root.source() + ": " + noun + " '" + out[i].name + "' is defined twice");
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
  for (auto& [driver, weight] : out.driven_by) {
    const std::string twin = MirrorName(driver);
    if (!twin.empty()) driver = twin;
  }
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
  const nlohmann::json document = internal::ParseJson(json_text, source);
  const Field f(document, std::string(source));
  f.Object("a rig ({\"facies_rig\": 1, ...})");
  f.Get("facies_rig", "the rig format's version").AsVersion(kRigSpecVersion);
  RigSpec spec;
  spec.name = f.String("name", "");
  if (const auto scale = f.Find("face_scale")) {
    const std::vector<std::string> ends = scale->AsStrings("[landmark, landmark]");
    if (ends.size() != 2) scale->Expected("[landmark, landmark]");
    spec.scale_from = ends[0];
    spec.scale_to = ends[1];
  }
  if (f.Has("linear_model"))
    spec.linear_model = EnumOf(f.Get("linear_model"), {LinearModel::kWaters, LinearModel::kLee});
  if (f.Has("combine")) {
    spec.combine = EnumOf(f.Get("combine"), {CombineMode::kIndependent, CombineMode::kSequential});
  }
  const Field jaw = f.Get("jaw", "{\"pivot_left\": ..., \"pivot_right\": ..., ...}");
  jaw.Object();
  spec.jaw.pivot_left = Point(jaw, "pivot_left");
  spec.jaw.pivot_right = Point(jaw, "pivot_right");
  spec.jaw.max_open_deg = jaw.Float("max_open_deg", Range::OpenClosed(0.0, 45.0), {}, "degrees");
  spec.jaw.max_forward = jaw.Float("max_forward", Range::Any(), {}, kUnits);
  spec.jaw.max_side = jaw.Float("max_side", Range::Any(), {}, kUnits);
  // The other stages' reach (optional, each field defaulting to the built-in head's).
  const Range kAngle = Range::OpenClosed(0.0, 90.0);
  if (const auto tongue = f.Find("tongue")) {
    tongue->Object();
    spec.tongue.max_out =
        tongue->Float("max_out", Range::OpenClosed(0.0, 1.0), spec.tongue.max_out, kUnits);
  }
  if (const auto eyes = f.Find("eyes")) {
    eyes->Object();
    spec.eyes.max_yaw_deg = eyes->Float("max_yaw_deg", kAngle, spec.eyes.max_yaw_deg, "degrees");
    spec.eyes.max_pitch_deg =
        eyes->Float("max_pitch_deg", kAngle, spec.eyes.max_pitch_deg, "degrees");
    spec.eyes.max_wide_deg = eyes->Float("max_wide_deg", kAngle, spec.eyes.max_wide_deg, "degrees");
    const Range follow = Range::Closed(0.0, 1.5), share = Range::Closed(0.0, 1.0);
    const Range slide = Range::Closed(0.0, 0.2);
    EyesSpec& e = spec.eyes;
    e.upper_follow_up = eyes->Float("upper_follow_up", follow, e.upper_follow_up, "a share");
    e.upper_follow_down = eyes->Float("upper_follow_down", follow, e.upper_follow_down, "a share");
    e.lower_follow = eyes->Float("lower_follow", follow, e.lower_follow, "a share");
    e.yaw_follow = eyes->Float("yaw_follow", follow, e.yaw_follow, "a share");
    e.blink_upper_share = eyes->Float("blink_upper_share", share, e.blink_upper_share, "a share");
    e.blink_medial = eyes->Float("blink_medial", slide, e.blink_medial, kUnits);
    e.squint_upper = eyes->Float("squint_upper", share, e.squint_upper, "a share");
    e.squint_lower = eyes->Float("squint_lower", share, e.squint_lower, "a share");
    e.squint_medial = eyes->Float("squint_medial", slide, e.squint_medial, kUnits);
  }
  if (const auto head = f.Find("head")) {
    head->Object();
    spec.head.max_yaw_deg = head->Float("max_yaw_deg", kAngle, spec.head.max_yaw_deg, "degrees");
    spec.head.max_pitch_deg =
        head->Float("max_pitch_deg", kAngle, spec.head.max_pitch_deg, "degrees");
    spec.head.max_roll_deg = head->Float("max_roll_deg", kAngle, spec.head.max_roll_deg, "degrees");
  }
  spec.muscles = ParseMirrored<MuscleSpec>(f, "muscles", "muscle", "muscle", ParseMuscle);
  if (f.Has("direct")) {
    spec.direct =
        ParseMirrored<DirectSpec>(f, "direct", "parameter", "direct parameter", ParseDirect);
  }
  spec.action_units = ParseConfigs(f, "action_units");
  spec.arkit = ParseConfigs(f, "arkit");
  spec.visemes = ParseConfigs(f, "visemes");
  if (const auto groups = f.Find("groups")) {
    for (const auto& [name, members] : groups->Members("{name: [parameter, ...]}"))
      spec.groups.emplace_back(name, members.AsStrings("an array of parameter names"));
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
  if (!m.driven_by.empty()) {
    ordered driven = ordered::object();
    for (const auto& [driver, weight] : m.driven_by) driven[driver] = Number(weight);
    out["driven_by"] = driven;
  }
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
    const EyesSpec& e = spec.eyes;
    root["eyes"] = {{"max_yaw_deg", Number(e.max_yaw_deg)},
                    {"max_pitch_deg", Number(e.max_pitch_deg)},
                    {"max_wide_deg", Number(e.max_wide_deg)},
                    {"upper_follow_up", Number(e.upper_follow_up)},
                    {"upper_follow_down", Number(e.upper_follow_down)},
                    {"lower_follow", Number(e.lower_follow)},
                    {"yaw_follow", Number(e.yaw_follow)},
                    {"blink_upper_share", Number(e.blink_upper_share)},
                    {"blink_medial", Number(e.blink_medial)},
                    {"squint_upper", Number(e.squint_upper)},
                    {"squint_lower", Number(e.squint_lower)},
                    {"squint_medial", Number(e.squint_medial)}};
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
