#include "studio/studio_face.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <thread>

#include "facies/core/error.h"
#include "facies/render/appearance.h"
#include "facies/render/vertex_paint.h"
#include "facies/rig/expressions.h"

namespace facies::studio {

namespace {

void AppendU32(std::string* out, uint32_t value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(value));
}
void AppendF32(std::string* out, float value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(value));
}

std::string PositionBytes(const Positions& positions) {
  // Positions is row-major #V by 3 floats: its storage is the Float32 array as it is.
  return std::string(reinterpret_cast<const char*>(positions.data()),
                     static_cast<size_t>(positions.size()) * sizeof(float));
}

}  // namespace

StudioFace::StudioFace(Rig rig)
    : rig_(std::move(rig)),
      pool_(std::max(1, std::min(4, static_cast<int>(std::thread::hardware_concurrency())))) {
  const Mesh& mesh = rig_.rest();
  const int materials = static_cast<int>(mesh.materials.size());
  // The renderer's paint: the page draws vertex colours, and leaves out what the renderer cuts
  // (a triangle with a cut corner: the cornea's cap, the lower lash cards).
  const std::vector<float> paint = VertexPaint(mesh);
  const auto cut = [&paint](int32_t v) { return paint[4 * static_cast<size_t>(v) + 3] < 0.5f; };
  for (size_t v = 0; v < paint.size() / 4; ++v) {
    for (int c = 0; c < 3; ++c) {
      colors_.push_back(
          static_cast<char>(std::lround(std::clamp(paint[4 * v + c], 0.0f, 1.0f) * 255)));
    }
  }
  // Triangles per material (the last bucket: faces without one).
  std::vector<std::vector<uint32_t>> buckets(materials + 1);
  for (int f = 0; f < mesh.NumFaces(); ++f) {
    int material = f < static_cast<int>(mesh.face_materials.size()) ? mesh.face_materials[f] : -1;
    if (material < 0 || material >= materials) material = materials;
    const auto face = mesh.Face(f);
    for (size_t c = 1; c + 1 < face.size(); ++c) {
      if (cut(face[0]) || cut(face[c]) || cut(face[c + 1])) continue;
      buckets[material].insert(buckets[material].end(),
                               {static_cast<uint32_t>(face[0]), static_cast<uint32_t>(face[c]),
                                static_cast<uint32_t>(face[c + 1])});
    }
  }
  nlohmann::json groups = nlohmann::json::array();
  nlohmann::json looks = nlohmann::json::array();
  size_t start = 0;
  for (int m = 0; m <= materials; ++m) {
    const Appearance look =
        m < materials ? AppearanceOf(mesh.materials[m]) : AppearanceOf(Look::kNone);
    looks.push_back(
        {{"name", m < materials ? mesh.materials[m].name : std::string("none")},
         {"color", {look.color.x(), look.color.y(), look.color.z()}},
         {"alpha", look.alpha},
         {"look", m < materials ? std::string(ToString(mesh.materials[m].look)) : "none"},
         {"specular", look.specular},
         {"shininess", look.shininess}});
    if (!buckets[m].empty()) {
      groups.push_back({{"start", start}, {"count", buckets[m].size()}, {"material", m}});
    }
    for (uint32_t index : buckets[m]) AppendU32(&indices_, index);
    start += buckets[m].size();
  }
  nlohmann::json landmarks = nlohmann::json::array();
  for (const Landmark& landmark : mesh.landmarks) {
    landmarks.push_back({{"name", landmark.name}, {"vertex", landmark.vertex}});
  }
  mesh_info_ = {{"vertices", mesh.NumVertices()},
                {"landmarks", landmarks},
                {"indices", start},
                {"materials", looks},
                {"groups", groups},
                {"meters_per_unit", mesh.MetersPerUnitOrCm()}};
}

nlohmann::json StudioFace::Info() const {
  // Each parameter's group: the first of the rig file's groups that lists it, else its stage.
  std::vector<std::string> group_of(rig_.params().size());
  nlohmann::json groups = nlohmann::json::array();
  for (const auto& [group, names] : rig_.spec().groups) {
    groups.push_back(group);
    for (const std::string& name : names) {
      const int index = rig_.FindParam(name);
      if (index >= 0 && group_of[index].empty()) group_of[index] = group;
    }
  }
  for (const RigParamRange& range : rig_.param_layout()) {
    for (int i = range.first; i < range.first + range.count; ++i) {
      if (group_of[i].empty()) {
        group_of[i] = range.stage;
        if (std::find(groups.begin(), groups.end(), range.stage) == groups.end()) {
          groups.push_back(range.stage);
        }
      }
    }
  }
  nlohmann::json params = nlohmann::json::array();
  for (size_t i = 0; i < rig_.params().size(); ++i) {
    const RigParam& param = rig_.params()[i];
    params.push_back(
        {{"name", param.name}, {"min", param.min}, {"max", param.max}, {"group", group_of[i]}});
  }
  nlohmann::json aus = nlohmann::json::array();
  for (const auto& [name, config] : rig_.spec().action_units) aus.push_back(name);
  nlohmann::json emotions = nlohmann::json::array();
  for (Emotion emotion : kEmotions) {
    if (emotion != Emotion::kNeutral) emotions.push_back(ToString(emotion));
  }
  return {{"params", params},
          {"groups", groups},
          {"aus", aus},
          {"emotions", emotions},
          {"arkit", ArkitBlendshapeNames()},
          {"visemes", VisemeNames()},
          {"mesh", mesh_info_},
          {"muscles", rig_.spec().muscles.size()}};
}

std::string StudioFace::RestPositions() const { return PositionBytes(rig_.rest().positions); }

nlohmann::json StudioFace::Muscles() const {
  nlohmann::json muscles = nlohmann::json::array();
  for (size_t m = 0; m < rig_.spec().muscles.size(); ++m) {
    nlohmann::json segments = nlohmann::json::array();
    for (const auto& [a, b] : rig_.MuscleOutline(static_cast<int>(m))) {
      for (float v : {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()}) segments.push_back(v);
    }
    muscles.push_back({{"name", rig_.params()[m].name}, {"segments", segments}});
  }
  return muscles;
}

RigParams StudioFace::Expression(const nlohmann::json& request) const {
  if (!request.is_object()) throw Error("pose: expected a JSON object");
  ExpressionBuilder builder(rig_);
  const auto entries = [&](const char* field,
                           const std::function<void(const std::string&, float)>& add) {
    if (!request.contains(field)) return;
    const nlohmann::json& object = request[field];
    if (!object.is_object()) throw Error(std::string("pose.") + field + ": expected an object");
    for (const auto& [name, value] : object.items()) {
      if (!value.is_number() || !std::isfinite(value.get<double>())) {
        throw Error(std::string("pose.") + field + "." + name + ": expected a finite number");
      }
      add(name, value.get<float>());
    }
  };
  entries("params", [&](const std::string& name, float v) { builder.AddParam(name, v); });
  entries("aus", [&](const std::string& name, float v) {
    builder.AddActionUnit(ParseActionUnit(name, std::to_string(std::clamp(v, 0.0f, 1.0f))));
  });
  entries("emotions", [&](const std::string& name, float v) {
    builder.AddEmotion(EmotionFromString(name), std::clamp(v, 0.0f, 1.0f));
  });
  entries("arkit", [&](const std::string& name, float v) {
    builder.AddArkit(name, std::clamp(v, 0.0f, 1.0f));
  });
  return builder.Finish();
}

RigParams StudioFace::FromBinary(const std::string& bytes) const {
  const size_t count = rig_.params().size();
  if (bytes.size() != count * sizeof(float)) {
    throw Error("pose: expected " + std::to_string(count) + " Float32 values (" +
                std::to_string(count * sizeof(float)) + " bytes), got " +
                std::to_string(bytes.size()) + " bytes");
  }
  RigParams params;
  params.values.resize(count);
  std::memcpy(params.values.data(), bytes.data(), bytes.size());
  for (size_t i = 0; i < count; ++i) {
    const RigParam& param = rig_.params()[i];
    if (!std::isfinite(params.values[i])) {
      throw Error("pose: " + param.name + ": expected a finite number");
    }
    params.values[i] = std::clamp(params.values[i], param.min, param.max);
  }
  return params;
}

std::string StudioFace::Deform(const RigParams& params, double* ms) const {
  Positions positions = rig_.rest().positions;
  const auto start = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex_);  // the pool is not reentrant
    rig_.Deform(params, &positions, &pool_);
  }
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return PositionBytes(positions);
}

const std::string& StudioFace::MorphTargets() const {
  std::lock_guard lock(mutex_);
  if (!morphs_.empty()) return morphs_;
  const Positions& rest = rig_.rest().positions;
  Positions posed = rest;
  std::string out;
  for (size_t p = 0; p < rig_.params().size(); ++p) {
    const RigParam& param = rig_.params()[p];
    for (float value : {param.max, param.min}) {
      std::vector<uint32_t> vertices;
      std::vector<float> offsets;
      if (value != 0.0f) {
        RigParams params = rig_.Neutral();
        params.values[p] = value;
        rig_.Deform(params, &posed, &pool_);
        for (int v = 0; v < posed.rows(); ++v) {
          const Vec3f d = (posed.row(v) - rest.row(v)).transpose();
          if (d.squaredNorm() > 1e-12f) {
            vertices.push_back(static_cast<uint32_t>(v));
            offsets.insert(offsets.end(), {d.x(), d.y(), d.z()});
          }
        }
      }
      AppendU32(&out, static_cast<uint32_t>(vertices.size()));
      for (uint32_t v : vertices) AppendU32(&out, v);
      for (float f : offsets) AppendF32(&out, f);
    }
  }
  morphs_ = std::move(out);
  return morphs_;
}

}  // namespace facies::studio
