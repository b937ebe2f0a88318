#include "facies/physics/physics_config.h"

#include <cstdio>
#include <string>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/limits.h"
#include "facies_internal/json_fields.h"

namespace facies {
namespace {

using internal::Field;
using internal::Range;

void ReadLayer(const Field& root, std::string_view name, LayerMaterial* layer) {
  const auto field = root.Find(name);
  if (!field) return;
  field->Object("a layer's material");
  layer->young_pa = field->Number("young_pa", Range::Open(0, 1e9), layer->young_pa, "pascals");
  layer->bulk_ratio = field->Number("bulk_ratio", Range::Closed(0, 1e4), layer->bulk_ratio);
  layer->damping_ratio = field->Number("damping_ratio", Range::Closed(0, 10), layer->damping_ratio);
  layer->knee_strain = field->Number("knee_strain", Range::Open(0, 10), layer->knee_strain);
  layer->high_ratio = field->Number("high_ratio", Range::Closed(1, 100), layer->high_ratio);
}

}  // namespace

namespace {

[[noreturn]] void BadSetting(const std::string& field, const std::string& expected, double value) {
  char got[32];
  std::snprintf(got, sizeof(got), "%g", value);
  throw Error("physics configuration: " + field + ": expected " + expected + ", got " + got);
}

void Count(const std::string& field, int value, int min, int max) {
  if (value < min || value > max)
    BadSetting(field, "a whole number in " + std::to_string(min) + ".." + std::to_string(max),
               value);
}

}  // namespace

void PhysicsConfig::Check() const {
  if (integrator != TissueIntegrator::kStatic && integrator != TissueIntegrator::kImplicit &&
      integrator != TissueIntegrator::kSymplectic)
    BadSetting("integrator", "static, implicit or symplectic", static_cast<int>(integrator));
  // The same ranges as the file's (PhysicsConfigFromJson).
  Count("substeps", substeps, 0, 10000);
  if (!(safety > 0 && safety <= 1)) BadSetting("safety", "a number in (0, 1]", safety);
  Count("sequence_iterations", sequence_iterations, 1, 100000);
  Count("implicit_iterations", implicit_iterations, 1, 1000);
  Count("implicit_linear_iterations", implicit_linear_iterations, 0, 1000);
  Count("static.iterations", static_iterations, 1, 100000);
  Count("static.linear_iterations", static_linear_iterations, 0, 1000);
  if (!(static_tolerance_mm > 0 && static_tolerance_mm < 10))
    BadSetting("static.tolerance_mm", "a number of mm in (0, 10)", static_tolerance_mm);
  tissue.Check();
}

PhysicsConfig PhysicsConfigFromJson(std::string_view text, std::string_view source_view) {
  const std::string source(source_view);
  const nlohmann::json document = internal::ParseJson(text, source);
  const Field root(document, source);
  root.Object("a physics configuration {\"facies_physics\": 1, ...}");
  root.Get("facies_physics", "a version number").AsVersion(kPhysicsConfigVersion);
  PhysicsConfig config;
  if (const auto integrator = root.Find("integrator")) {
    config.integrator =
        integrator->AsEnum<TissueIntegrator>({{"static", TissueIntegrator::kStatic},
                                              {"implicit", TissueIntegrator::kImplicit},
                                              {"symplectic", TissueIntegrator::kSymplectic}});
  }
  config.substeps = static_cast<int>(root.Integer("substeps", 0, 10000, config.substeps));
  config.safety = root.Number("safety", Range::OpenClosed(0, 1), config.safety);
  config.sequence_iterations =
      static_cast<int>(root.Integer("sequence_iterations", 1, 100000, config.sequence_iterations));
  config.implicit_iterations =
      static_cast<int>(root.Integer("implicit_iterations", 1, 1000, config.implicit_iterations));
  config.implicit_linear_iterations = static_cast<int>(
      root.Integer("implicit_linear_iterations", 0, 1000, config.implicit_linear_iterations));
  if (const auto statics = root.Find("static")) {
    statics->Object("{iterations, tolerance_mm, linear_iterations}");
    config.static_linear_iterations = static_cast<int>(
        statics->Integer("linear_iterations", 0, 1000, config.static_linear_iterations));
    config.static_iterations =
        static_cast<int>(statics->Integer("iterations", 1, 100000, config.static_iterations));
    config.static_tolerance_mm =
        statics->Number("tolerance_mm", Range::Open(0, 10), config.static_tolerance_mm, "mm");
  }
  TissueOptions& tissue = config.tissue;
  if (const auto layers = root.Find("layers")) {
    layers->Object("{dermis, fat, muscle}");
    ReadLayer(*layers, "dermis", &tissue.dermis);
    ReadLayer(*layers, "fat", &tissue.fat);
    ReadLayer(*layers, "muscle", &tissue.muscle);
  }
  tissue.density = root.Number("density", Range::Open(0, 1e5), tissue.density, "kg/m^3");
  tissue.dermis_mm = root.Float("dermis_mm", Range::Open(0, 20), tissue.dermis_mm, "mm");
  tissue.muscle_fraction =
      root.Float("muscle_fraction", Range::Open(0, 0.8), tissue.muscle_fraction);
  tissue.default_mm = root.Float("default_mm", Range::Open(0, 100), tissue.default_mm, "mm");
  tissue.spacing_mm = root.Float("spacing_mm", Range::Closed(1, 50), tissue.spacing_mm, "mm");
  tissue.normal_smoothing =
      static_cast<int>(root.Integer("normal_smoothing", 0, 100, tissue.normal_smoothing));
  tissue.muscle_gain = root.Float("muscle_gain", Range::Closed(0, 100), tissue.muscle_gain);
  tissue.tether_ratio = root.Float("tether_ratio", Range::Open(0, 1e4), tissue.tether_ratio);
  if (const auto table = root.Find("thickness")) {
    tissue.thickness.clear();
    for (const Field& entry : table->Elements("an array of {landmark, mm, radius, offset}")) {
      entry.Object("{landmark, mm, radius, offset}");
      ThicknessAnchor anchor;
      anchor.landmark = entry.String("landmark");
      anchor.millimetres = entry.Float("mm", Range::Open(0, 100), std::nullopt, "mm");
      anchor.radius = entry.Float("radius", Range::Open(0, 10), anchor.radius);
      if (const auto offset = entry.Find("offset")) anchor.offset = offset->AsVec3f();
      tissue.thickness.push_back(anchor);
    }
  }
  return config;
}

PhysicsConfig ReadPhysicsConfig(const std::filesystem::path& path) {
  return PhysicsConfigFromJson(ReadFileToString(path), path.string());
}

}  // namespace facies
