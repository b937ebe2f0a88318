#include "facies/calibrate/rig_calibration.h"

#include <ceres/ceres.h>
#include <ceres/dynamic_numeric_diff_cost_function.h>
#include <ceres/normal_prior.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include "facies/core/error.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

bool HasSide(std::string_view name, char side) {
  return name.find(side == 'L' ? "left" : "right") != std::string_view::npos;
}
bool IsMidline(std::string_view name) { return MirrorName(name).empty(); }

const ParamConfig* Find(const std::vector<std::pair<std::string, ParamConfig>>& table,
                        std::string_view key) {
  for (const auto& [name, config] : table) {
    if (name == key) return &config;
  }
  return nullptr;
}

// The entries of a recipe that move one side (expressions.h OneSideOf), without those it sets
// to 0 (they are no activation of this side's shape).
ParamConfig OneSide(const ParamConfig& config, char side) {
  ParamConfig out;
  for (const auto& entry : OneSideOf(config, side)) {
    if (entry.second != 0.0f) out.push_back(entry);
  }
  return out;
}

// Where a label's recipe lives in the rig file: the table entry and the side it takes of it.
struct RecipeKey {
  bool arkit = true;
  std::string key;
  char side = 0;
};

std::optional<RecipeKey> FindRecipeKey(const RigSpec& spec, std::string_view label) {
  const std::string arkit = ArkitLabel(label);
  if (Find(spec.arkit, arkit)) return RecipeKey{true, arkit, 0};
  std::string base(label);
  char side = 0;
  if (base.size() > 2 && (base.ends_with("_L") || base.ends_with("_R"))) {
    side = base.back();
    base.resize(base.size() - 2);
  }
  if (side != 0 && Find(spec.arkit, base)) return RecipeKey{true, base, side};
  if (base == "cheekRaiser") base = "AU6";
  if (base.starts_with("AU")) base = base.substr(2);
  if (Find(spec.action_units, base)) return RecipeKey{false, base, side};
  return std::nullopt;
}

// The action units that are an ARKit shape (both sides), which take its calibrated recipe.
constexpr std::pair<const char*, const char*> kActionUnitShapes[] = {
    {"1", "browInnerUp"},      {"4", "browDown"},      {"10", "mouthUpperUp"},
    {"12", "mouthSmile"},      {"15", "mouthFrown"},   {"16", "mouthLowerDown"},
    {"17", "mouthShrugLower"}, {"20", "mouthStretch"}, {"24", "mouthPress"}};

// --- The fitted parameters of one muscle, as its kind lays them out (FitLayout) -------------

// The muscle with the block's numbers set.
MuscleSpec FromValues(const MuscleSpec& seed, const double* x) {
  MuscleSpec m = seed;
  m.kind = FromFitValues(seed.kind, x);
  return m;
}

// --- The problem --------------------------------------------------------------------------------

// One fitted muscle: the left twin of a pair (its right twin mirrors it) or a midline muscle.
struct Block {
  Block(int muscle, int twin, const MuscleSpec& spec, float travel, std::vector<float> mask)
      : muscle(muscle), twin(twin), mask(std::move(mask)) {
    MuscleFitLayout layout = FitLayout(spec.kind, travel);
    x = std::move(layout.values);
    lower = std::move(layout.lower);
    upper = std::move(layout.upper);
    point_values = layout.point_values;
  }
  int muscle = -1, twin = -1;
  std::vector<double> x, lower, upper;  // the muscle's numbers and their physiological bounds
  int point_values = 0;                 // the leading numbers that are point offsets
  std::vector<float> mask, twin_mask;
};

struct Problem {
  const Rig* rig = nullptr;
  std::vector<int32_t> vertices;       // residual vertices (the area)
  std::vector<int32_t> landmark_rows;  // rows of `vertices` that are landmarks
  std::vector<Vec3f> normals;          // each residual vertex's rest normal (the metrics')
  std::vector<Block> blocks;
  std::map<int, std::pair<int, bool>> block_of;  // muscle -> (block, is the twin)
};

// The displacement field (3 per residual vertex) of block b's muscle or twin at full
// contraction, scaled by `scale` and added to `out`.
void AddField(const Problem& problem, int b, bool twin, const double* x, double scale,
              double* out) {
  const Block& block = problem.blocks[b];
  const Rig& rig = *problem.rig;
  MuscleSpec spec = FromValues(rig.spec().muscles[block.muscle], x);
  if (twin) spec = Mirror(spec);
  const PlacedMuscle placed = rig.Place(spec, spec.name);
  const std::vector<float>& mask = twin ? block.twin_mask : block.mask;
  const Positions& rest = rig.rest().positions;
  const Positions& normals = rig.rest_normals();
  for (size_t i = 0; i < problem.vertices.size(); ++i) {
    const int v = problem.vertices[i];
    if (mask[v] == 0.0f) continue;
    const Vec3f d = MuscleDisplacement(placed, rest.row(v), normals.row(v), 1.0f);
    if (d.x() == 0.0f && d.y() == 0.0f && d.z() == 0.0f) continue;
    for (int c = 0; c < 3; ++c) out[3 * i + c] += scale * mask[v] * d[c];
  }
}

// The landmarks' residuals count again, this many times: the targets hold each landmark.
constexpr double kLandmarkWeight = 8.0;
// Motion along the skin's normal of the wrong sign (or under kNormalMargin of the authored
// motion's) costs a one-sided residual of this weight per vertex: a squared error alone lets
// the skin dip where the authored skin bulges, as long as it is small (the normal-sign target).
constexpr double kNormalWeight = 1.0;
constexpr double kNormalMargin = 0.2;

// The residuals of one example: weight * (sum_j a_j F_j + fixed - target) over the area's
// vertices, then again over its landmarks times kLandmarkWeight, then the normal hinge per
// vertex. Parameter blocks: the muscle
// blocks the recipe uses, then its activations. Jacobians by central differences.
class ExampleCost : public ceres::CostFunction {
 public:
  struct Entry {
    int block_slot;  // index among this cost's muscle blocks
    int block;
    bool twin;
    // Passive tissue (MuscleSpec::driven_by): its activation is weight x the entries it names
    // (indices among the recipe's entries), clamped to [0, 1]; it has no activation of its own.
    std::vector<std::pair<int, double>> drivers;
  };
  ExampleCost(const Problem* problem, std::vector<Entry> entries, std::vector<int> blocks,
              std::vector<double> fixed_minus_target, std::vector<double> target_normal,
              double weight)
      : problem_(problem),
        entries_(std::move(entries)),
        blocks_(std::move(blocks)),
        offset_(std::move(fixed_minus_target)),
        target_normal_(std::move(target_normal)),
        weight_(weight) {
    for (int b : blocks_) mutable_parameter_block_sizes()->push_back(problem_->blocks[b].x.size());
    for (const Entry& e : entries_) recipe_entries_ += e.drivers.empty() ? 1 : 0;
    mutable_parameter_block_sizes()->push_back(recipe_entries_);
    set_num_residuals(
        static_cast<int>(4 * problem_->vertices.size() + 3 * problem_->landmark_rows.size()));
  }

  bool Evaluate(const double* const* params, double* residuals, double** jacobians) const override {
    const size_t n = 3 * problem_->vertices.size();
    // Each entry's activation: the recipe's, or a driven entry's from its drivers (and
    // whether it is inside [0, 1], where it passes its drivers' derivatives on).
    std::vector<double> a(params[blocks_.size()], params[blocks_.size()] + recipe_entries_);
    std::vector<char> passes(entries_.size(), 0);
    for (size_t j = recipe_entries_; j < entries_.size(); ++j) {
      double k = 0.0;
      for (const auto& [driver, weight] : entries_[j].drivers) k += weight * a[driver];
      passes[j] = k > 0.0 && k < 1.0;
      a.push_back(std::clamp(k, 0.0, 1.0));
    }
    std::vector<std::vector<double>> fields(entries_.size(), std::vector<double>(n, 0.0));
    std::vector<double> sum = offset_;
    for (size_t j = 0; j < entries_.size(); ++j) {
      const Entry& e = entries_[j];
      AddField(*problem_, e.block, e.twin, params[e.block_slot], 1.0, fields[j].data());
      for (size_t r = 0; r < n; ++r) sum[r] += a[j] * fields[j][r];
    }
    Write(sum, residuals);
    // The hinge rows: the made motion along the normal, of the authored sign.
    const size_t base = n + 3 * problem_->landmark_rows.size();
    std::vector<char> active(problem_->vertices.size(), 0);
    for (size_t i = 0; i < problem_->vertices.size(); ++i) {
      const double t = target_normal_[i];
      residuals[base + i] = 0.0;
      if (t == 0.0) continue;
      const double made = Normal(sum.data(), i) + t;
      const double s = t > 0 ? 1.0 : -1.0;
      const double h = s * made - kNormalMargin * std::abs(t);
      if (h < 0) {
        active[i] = 1;
        residuals[base + i] = kNormalWeight * weight_ * h;
      }
    }
    if (jacobians == nullptr) return true;
    const int rows = num_residuals();
    if (double* J = jacobians[blocks_.size()]) {
      const int cols = recipe_entries_;
      std::vector<double> column(rows);
      for (int j = 0; j < cols; ++j) {
        std::vector<double> field = fields[j];  // with the tissue it drives
        for (size_t d = recipe_entries_; d < entries_.size(); ++d) {
          if (!passes[d]) continue;
          for (const auto& [driver, weight] : entries_[d].drivers) {
            if (driver != j) continue;
            for (size_t r = 0; r < n; ++r) field[r] += weight * fields[d][r];
          }
        }
        Write(field, column.data());
        WriteHinge(field, active, column.data());
        for (int r = 0; r < rows; ++r) J[r * cols + j] = column[r];
      }
    }
    for (size_t slot = 0; slot < blocks_.size(); ++slot) {
      double* J = jacobians[slot];
      if (J == nullptr) continue;
      const int cols = static_cast<int>(problem_->blocks[blocks_[slot]].x.size());
      std::vector<double> x(params[slot], params[slot] + cols);
      std::vector<double> diff(n), column(rows);
      for (int k = 0; k < cols; ++k) {
        const double h = 1e-3 * std::max(1.0, std::abs(x[k]));
        std::fill(diff.begin(), diff.end(), 0.0);
        for (const Entry& e : entries_) {
          if (e.block_slot != static_cast<int>(slot)) continue;
          const double aj = a[&e - entries_.data()];  // a driven entry's too
          if (aj == 0.0) continue;
          x[k] = params[slot][k] + h;
          AddField(*problem_, e.block, e.twin, x.data(), aj / (2 * h), diff.data());
          x[k] = params[slot][k] - h;
          AddField(*problem_, e.block, e.twin, x.data(), -aj / (2 * h), diff.data());
          x[k] = params[slot][k];
        }
        Write(diff, column.data());
        WriteHinge(diff, active, column.data());
        for (int r = 0; r < rows; ++r) J[r * cols + k] = column[r];
      }
    }
    return true;
  }

 private:
  double Normal(const double* values, size_t i) const {
    const Vec3f& nn = problem_->normals[i];
    return values[3 * i] * nn.x() + values[3 * i + 1] * nn.y() + values[3 * i + 2] * nn.z();
  }
  void WriteHinge(const std::vector<double>& column, const std::vector<char>& active,
                  double* out) const {
    const size_t base = column.size() + 3 * problem_->landmark_rows.size();
    for (size_t i = 0; i < problem_->vertices.size(); ++i) {
      out[base + i] = active[i] ? kNormalWeight * weight_ * (target_normal_[i] > 0 ? 1.0 : -1.0) *
                                      Normal(column.data(), i)
                                : 0.0;
    }
  }
  // Weighted vertex rows, then the landmark rows again with their extra weight.
  void Write(const std::vector<double>& values, double* out) const {
    const size_t n = values.size();
    for (size_t r = 0; r < n; ++r) out[r] = weight_ * values[r];
    for (size_t l = 0; l < problem_->landmark_rows.size(); ++l) {
      for (int c = 0; c < 3; ++c) {
        out[n + 3 * l + c] = kLandmarkWeight * weight_ * values[3 * problem_->landmark_rows[l] + c];
      }
    }
  }

  const Problem* problem_;
  std::vector<Entry> entries_;
  std::vector<int> blocks_;
  std::vector<double> offset_;
  std::vector<double> target_normal_;  // per vertex; 0 where the target moves <= 0.5 mm
  double weight_;
  int recipe_entries_ = 0;  // the first entries, with activations; driven ones follow
};

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(const std::function<void(int, double)>& callback) : callback_(callback) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (callback_) callback_(summary.iteration, summary.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int, double)>& callback_;
};

bool IsMuscle(const RigSpec& spec, const std::string& name) {
  for (const MuscleSpec& m : spec.muscles) {
    if (m.name == name) return true;
  }
  return false;
}

float Round4(double value) { return static_cast<float>(std::round(value * 1e4) / 1e4); }

// The rig's shape for a recipe: posed minus rest.
Positions RecipeShape(const Rig& rig, const ParamConfig& recipe) {
  ExpressionBuilder builder(rig);  // sums, then clamps to each parameter's range
  for (const auto& [name, value] : recipe) builder.AddParam(name, value);
  Positions posed;
  rig.Deform(builder.Finish(), &posed);
  return posed - rig.rest().positions;
}

// ARKit's mouthClose is the lips closing over an open jaw: its example is an offset from
// jawOpen, and it is compared (not fitted) as the difference it makes to jawOpen.
const char* OnTopOf(std::string_view label) { return label == "mouthClose" ? "jawOpen" : nullptr; }

// Muscles that may join a label's recipe (at 0, for the fit to set): those on the label's side
// (or the midline) whose rest field points the target's way over the face (cosine > 0.15), the
// best kMaxCandidates of them.
constexpr int kMaxCandidates = 4;
std::vector<std::string> Candidates(const Rig& rig, const Positions& target, const ShapeArea& area,
                                    const std::string& label,
                                    const std::vector<std::string>& have) {
  const char side = label.ends_with("_L") || label.ends_with("Left")    ? 'L'
                    : label.ends_with("_R") || label.ends_with("Right") ? 'R'
                                                                        : 0;
  std::vector<float> in_area(rig.rest().NumVertices(), 0.0f);
  double target2 = 0.0;
  for (int v : area.vertices) {
    in_area[v] = 1.0f;
    target2 += target.row(v).squaredNorm();
  }
  std::vector<std::pair<double, std::string>> scored;
  const std::vector<MuscleSpec>& muscles = rig.spec().muscles;
  for (size_t m = 0; m < muscles.size(); ++m) {
    const std::string& name = muscles[m].name;
    if (!muscles[m].driven_by.empty()) continue;  // passive tissue follows its drivers
    if (std::find(have.begin(), have.end(), name) != have.end()) continue;
    if (side != 0 && !IsMidline(name) && !HasSide(name, side)) continue;
    const Rig::Influence& influence = rig.influence(static_cast<int>(m));
    double dot = 0.0, field2 = 0.0;
    for (size_t i = 0; i < influence.vertices.size(); ++i) {
      const int v = influence.vertices[i];
      if (in_area[v] == 0.0f) continue;
      dot += influence.displacement[i].cast<double>().dot(target.row(v).cast<double>());
      field2 += influence.displacement[i].squaredNorm();
    }
    if (field2 == 0.0 || target2 == 0.0) continue;
    const double cosine = dot / std::sqrt(field2 * target2);
    if (cosine > 0.15) scored.emplace_back(-cosine, name);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (size_t i = 0; i < scored.size() && i < kMaxCandidates; ++i) out.push_back(scored[i].second);
  return out;
}

}  // namespace

std::optional<ParamConfig> LabelRecipe(const RigSpec& spec, std::string_view label) {
  const std::optional<RecipeKey> key = FindRecipeKey(spec, label);
  if (!key) return std::nullopt;
  const ParamConfig& config = *Find(key->arkit ? spec.arkit : spec.action_units, key->key);
  return key->side ? OneSide(config, key->side) : config;
}

std::optional<Positions> RigShapeForLabel(const Rig& rig, std::string_view label) {
  const std::optional<ParamConfig> recipe = LabelRecipe(rig.spec(), label);
  if (!recipe) return std::nullopt;
  const char* base = OnTopOf(label);
  if (base == nullptr) return RecipeShape(rig, *recipe);
  // Measured on another shape: the difference it makes to that one.
  const ParamConfig under = *LabelRecipe(rig.spec(), base);
  ParamConfig both = under;
  both.insert(both.end(), recipe->begin(), recipe->end());
  return Positions(RecipeShape(rig, both) - RecipeShape(rig, under));
}

std::vector<ShapeReport> CompareWithExamples(const Rig& rig,
                                             const std::vector<ExampleShape>& examples,
                                             const ShapeArea& area) {
  std::vector<ShapeReport> reports;
  for (const ExampleShape& example : examples) {
    ShapeReport report;
    report.label = example.label;
    const std::optional<Positions> made = RigShapeForLabel(rig, example.label);
    report.modelled = made.has_value();
    if (made) {
      const ParamConfig recipe = *LabelRecipe(rig.spec(), example.label);
      for (const auto& [name, value] : recipe)
        report.fitted |= IsMuscle(rig.spec(), name) && OnTopOf(example.label) == nullptr;
    }
    report.before =
        CompareShapes(area, made ? *made : Positions(Positions::Zero(example.offsets.rows(), 3)),
                      example.offsets);
    reports.push_back(report);
  }
  return reports;
}

namespace {

// The jaw's pivots (left, the right one mirrored), opening angle and slides, fitted to the
// examples of jawOpen, jawForward, jawLeft and jawRight: each evaluation builds the rig, as the
// jaw's vertex weights follow its pivot.
// An example's residual weight in the jaw's and the lids' fits: 1 / its RMS motion over the
// area, so that each shape counts alike whatever its size, computed once per example. (The
// muscle fit sums the same while it builds its offsets, in float per component: the shipped
// rig is what that order gives.)
double ExampleWeight(const ExampleShape& example, const ShapeArea& area) {
  double norm2 = 0.0;
  for (int v : area.vertices) norm2 += example.offsets.row(v).squaredNorm();
  return 1.0 / std::sqrt(std::max(norm2 / area.vertices.size(), 1e-12));
}

// The rows of the area's vertices that are landmarks.
std::vector<int32_t> LandmarkRows(const ShapeArea& area) {
  std::vector<int32_t> rows;
  for (size_t i = 0; i < area.vertices.size(); ++i) {
    if (std::find(area.landmarks.begin(), area.landmarks.end(), area.vertices[i]) !=
        area.landmarks.end())
      rows.push_back(static_cast<int32_t>(i));
  }
  return rows;
}

class JawCost {
 public:
  JawCost(const RigSpec& seed, const Mesh& head, const std::vector<const ExampleShape*>& examples,
          const ShapeArea& area)
      : seed_(seed), head_(head), examples_(examples), area_(area) {
    for (const ExampleShape* example : examples_) weights_.push_back(ExampleWeight(*example, area));
  }
  int NumResiduals() const {
    return static_cast<int>(examples_.size() * 3 * area_.vertices.size());
  }
  bool operator()(double const* const* params, double* residuals) const {
    RigSpec spec = seed_;
    Apply(params[0], &spec.jaw);
    const Rig rig = Rig::Build(spec, head_);
    int r = 0;
    for (size_t e = 0; e < examples_.size(); ++e) {
      const ExampleShape* example = examples_[e];
      const Positions made = *RigShapeForLabel(rig, example->label);
      const double weight = weights_[e];
      for (int v : area_.vertices) {
        for (int c = 0; c < 3; ++c) residuals[r++] = weight * (made(v, c) - example->offsets(v, c));
      }
    }
    return true;
  }
  // The spec's jaw from the parameters (rounded as the rig file keeps them, when `round`).
  static void Apply(const double* x, JawSpec* jaw, bool round = false) {
    auto f = [round](double value) { return round ? Round4(value) : static_cast<float>(value); };
    jaw->pivot_left.offset = Vec3f(f(x[0]), f(x[1]), f(x[2]));
    jaw->pivot_right.offset =
        Vec3f(-jaw->pivot_left.offset.x(), jaw->pivot_left.offset.y(), jaw->pivot_left.offset.z());
    jaw->max_open_deg = f(x[3]);
    jaw->max_forward = f(x[4]);
    jaw->max_side = f(x[5]);
  }

 private:
  const RigSpec& seed_;
  const Mesh& head_;
  std::vector<const ExampleShape*> examples_;
  const ShapeArea& area_;
  std::vector<double> weights_;  // per example (ExampleWeight)
};

// The jaw's and the lids' fits: a few parameters, each evaluation posing the examples.
void SolveSmall(const RigCalibrationOptions& options, ceres::Problem* problem) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = 30;
  solver.num_threads = std::max(1, options.threads);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, problem, &summary);
}

// The residuals of the lids' fit: the eye shapes over the area (landmarks again, weighted), on
// the rig restricted to the area, with the candidate lids (no rebuild: Rig::WithEyes).
class EyeCost {
 public:
  EyeCost(const Rig& restricted, const std::vector<const ExampleShape*>& examples,
          const ShapeArea& area)
      : rig_(restricted), examples_(examples), area_(area), landmark_rows_(LandmarkRows(area)) {
    for (const ExampleShape* example : examples_) weights_.push_back(ExampleWeight(*example, area));
  }
  static constexpr int kParams = 10;
  int NumResiduals() const {
    return static_cast<int>(examples_.size() * 3 * (area_.vertices.size() + landmark_rows_.size()));
  }
  bool operator()(double const* const* params, double* residuals) const {
    EyesSpec eyes = rig_.spec().eyes;
    Apply(params[0], &eyes);
    const Rig rig = rig_.WithEyes(eyes);
    double* r = residuals;
    for (size_t e = 0; e < examples_.size(); ++e) {
      const ExampleShape* example = examples_[e];
      const Positions made = *RigShapeForLabel(rig, example->label);
      const double weight = weights_[e];
      auto error = [&](size_t i, int c) {
        return weight * (made(i, c) - example->offsets(area_.vertices[i], c));
      };
      for (size_t i = 0; i < area_.vertices.size(); ++i) {
        for (int c = 0; c < 3; ++c) *r++ = error(i, c);
      }
      for (int i : landmark_rows_) {
        for (int c = 0; c < 3; ++c) *r++ = kLandmarkWeight * error(i, c);
      }
    }
    return true;
  }
  static std::vector<double> Values(const EyesSpec& e) {
    return {e.upper_follow_up,   e.upper_follow_down, e.lower_follow, e.yaw_follow,
            e.blink_upper_share, e.blink_medial,      e.squint_upper, e.squint_lower,
            e.squint_medial,     e.max_wide_deg};
  }
  // The spec's lids from the parameters (rounded as the rig file keeps them, when `round`).
  static void Apply(const double* x, EyesSpec* e, bool round = false) {
    auto f = [round](double value) { return round ? Round4(value) : static_cast<float>(value); };
    e->upper_follow_up = f(x[0]);
    e->upper_follow_down = f(x[1]);
    e->lower_follow = f(x[2]);
    e->yaw_follow = f(x[3]);
    e->blink_upper_share = f(x[4]);
    e->blink_medial = f(x[5]);
    e->squint_upper = f(x[6]);
    e->squint_lower = f(x[7]);
    e->squint_medial = f(x[8]);
    e->max_wide_deg = f(x[9]);
  }

 private:
  const Rig& rig_;
  std::vector<const ExampleShape*> examples_;
  const ShapeArea& area_;
  std::vector<int32_t> landmark_rows_;
  std::vector<double> weights_;  // per example (ExampleWeight)
};

// The lids (their follow of the gaze, blink and squint shares and slides, the wide lift)
// fitted to the shapes whose recipes move the eyes (eyeBlink, eyeSquint, eyeWide, eyeLook*),
// posed with the seed's muscles where a recipe has some (the squint's orbicularis oculi).
EyesSpec FitEyes(const RigSpec& seed, const Mesh& head, const std::vector<ExampleShape>& examples,
                 const ShapeArea& area, const RigCalibrationOptions& options) {
  std::vector<const ExampleShape*> eye_examples;
  for (const ExampleShape& example : examples) {
    const std::optional<ParamConfig> recipe = LabelRecipe(seed, example.label);
    if (!recipe || OnTopOf(example.label) != nullptr) continue;
    bool moves_eyes = false;
    for (const auto& [name, value] : *recipe)
      moves_eyes |= name.starts_with("eyelid_") || name.starts_with("eye_");
    if (moves_eyes) eye_examples.push_back(&example);
  }
  if (eye_examples.empty() || !options.fit_geometry) return seed.eyes;
  const Rig restricted = Rig::Build(seed, head).Restrict(area.vertices);
  std::vector<double> x = EyeCost::Values(seed.eyes);
  const EyeCost* functor = new EyeCost(restricted, eye_examples, area);
  auto* cost = new ceres::DynamicNumericDiffCostFunction<EyeCost>(functor);
  cost->AddParameterBlock(EyeCost::kParams);
  cost->SetNumResiduals(functor->NumResiduals());
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  // Physiological ranges: follows up to 1.2 of the gaze, slides up to 0.05 face scales (4 mm).
  const double lower[EyeCost::kParams] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 4};
  const double upper[EyeCost::kParams] = {1.2, 1.2, 1.2, 1.2, 1.0, 0.05, 0.6, 0.6, 0.05, 30};
  for (int i = 0; i < EyeCost::kParams; ++i) {
    problem.SetParameterLowerBound(x.data(), i, lower[i]);
    problem.SetParameterUpperBound(x.data(), i, upper[i]);
  }
  SolveSmall(options, &problem);
  EyesSpec out = seed.eyes;
  EyeCost::Apply(x.data(), &out, /*round=*/true);
  return out;
}

JawSpec FitJaw(const RigSpec& seed, const Mesh& head, const std::vector<ExampleShape>& examples,
               const ShapeArea& area, const RigCalibrationOptions& options) {
  std::vector<const ExampleShape*> jaw_examples;
  for (const ExampleShape& example : examples) {
    const std::optional<ParamConfig> recipe = LabelRecipe(seed, example.label);
    if (!recipe || OnTopOf(example.label) != nullptr) continue;
    bool jaw_only = !recipe->empty();
    for (const auto& [name, value] : *recipe) jaw_only &= name.starts_with("jaw_");
    if (jaw_only) jaw_examples.push_back(&example);
  }
  if (jaw_examples.empty() || !options.fit_geometry) return seed.jaw;
  const JawSpec& jaw = seed.jaw;
  std::vector<double> x = {jaw.pivot_left.offset.x(), jaw.pivot_left.offset.y(),
                           jaw.pivot_left.offset.z(), jaw.max_open_deg,
                           jaw.max_forward,           jaw.max_side};
  const JawCost* functor = new JawCost(seed, head, jaw_examples, area);
  auto* cost = new ceres::DynamicNumericDiffCostFunction<JawCost>(functor);
  cost->AddParameterBlock(static_cast<int>(x.size()));
  cost->SetNumResiduals(functor->NumResiduals());
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  const double travel = 2.0 * options.attachment_travel;  // the joint is deep and uncertain
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(x.data(), i, x[i] - travel);
    problem.SetParameterUpperBound(x.data(), i, x[i] + travel);
  }
  const double lower[] = {5.0, 0.0, 0.0}, upper[] = {40.0, 0.3, 0.3};
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(x.data(), 3 + i, lower[i]);
    problem.SetParameterUpperBound(x.data(), 3 + i, upper[i]);
  }
  SolveSmall(options, &problem);
  JawSpec out = seed.jaw;
  JawCost::Apply(x.data(), &out, /*round=*/true);
  return out;
}

}  // namespace

CalibratedRig CalibrateRig(const RigSpec& input, const Mesh& head,
                           const std::vector<ExampleShape>& examples,
                           const RigCalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ShapeArea area = FaceShapeArea(head);
  for (const ExampleShape& example : examples) {
    if (example.offsets.rows() != head.NumVertices())
      throw Error("example '" + example.label + "': not a shape of this head");
  }
  CalibratedRig out;
  const std::vector<ShapeReport> before =
      CompareWithExamples(Rig::Build(input, head), examples, area);
  // The jaw first: the muscles' examples that open it then see the fitted jaw.
  RigSpec seed = input;
  seed.jaw = FitJaw(input, head, examples, area, options);
  seed.eyes = FitEyes(seed, head, examples, area, options);
  const Rig rig = Rig::Build(seed, head);
  out.summary.shapes = CompareWithExamples(rig, examples, area);
  for (size_t e = 0; e < before.size(); ++e) out.summary.shapes[e].before = before[e].before;

  Problem problem;
  problem.rig = &rig;
  problem.vertices = area.vertices;
  for (int32_t v : problem.vertices) problem.normals.push_back(area.normals.row(v));
  problem.landmark_rows = LandmarkRows(area);
  auto muscle_index = [&](const std::string& name) {
    for (size_t m = 0; m < seed.muscles.size(); ++m) {
      if (seed.muscles[m].name == name) return static_cast<int>(m);
    }
    return -1;
  };
  // The block of a muscle, made on first use: a left twin or a midline muscle is fitted, a
  // right twin follows its left one.
  auto block_for = [&](int m) -> std::pair<int, bool> {
    if (const auto it = problem.block_of.find(m); it != problem.block_of.end()) return it->second;
    const std::string& name = seed.muscles[m].name;
    const bool right = HasSide(name, 'R');
    const int primary = right ? muscle_index(MirrorName(name)) : m;
    const int twin = right ? m : muscle_index(MirrorName(name));
    const float travel = options.attachment_travel;
    if (primary < 0) {  // a right muscle without a left one: fitted on its own
      problem.blocks.emplace_back(m, -1, seed.muscles[m], travel,
                                  rig.Mask(seed.muscles[m].parts, seed.muscles[m].region));
      return problem.block_of[m] = {static_cast<int>(problem.blocks.size()) - 1, false};
    }
    const MuscleSpec& p = seed.muscles[primary];
    Block block(primary, twin, p, travel, rig.Mask(p.parts, p.region));
    if (twin >= 0) block.twin_mask = rig.Mask(seed.muscles[twin].parts, seed.muscles[twin].region);
    problem.blocks.push_back(std::move(block));
    const int b = static_cast<int>(problem.blocks.size()) - 1;
    problem.block_of[primary] = {b, false};
    if (twin >= 0) problem.block_of[twin] = {b, true};
    return problem.block_of[m];
  };

  // One activation block per fitted example; the right one of a left/right pair of examples
  // shares its left twin's, mirrored, so the recipes stay symmetric.
  struct Fitted {
    size_t example;
    RecipeKey key;
    std::vector<std::string> names;  // the muscles of its recipe, in activation order
    std::vector<double>* activations;
  };
  std::vector<Fitted> fitted;
  std::map<std::string, std::vector<double>> activation_blocks;  // by the left label
  std::map<std::string, std::vector<std::string>> activation_names;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem solver_problem(problem_options);
  // Activations are keyed before any block is added, so their storage does not move.
  for (size_t e = 0; e < examples.size(); ++e) {
    if (!out.summary.shapes[e].fitted) continue;
    const std::string& label = examples[e].label;
    std::string left_label = label;
    for (auto [from, to] : {std::pair<const char*, const char*>{"_R", "_L"}, {"Right", "Left"}}) {
      if (label.ends_with(from))
        left_label = label.substr(0, label.size() - std::strlen(from)) + to;
    }
    const bool mirrored = left_label != label &&
                          std::any_of(examples.begin(), examples.end(),
                                      [&](const ExampleShape& x) { return x.label == left_label; });
    const std::string key = mirrored ? left_label : label;
    const ParamConfig recipe = *LabelRecipe(seed, examples[e].label);
    if (!activation_blocks.count(key)) {
      const ParamConfig source = mirrored ? *LabelRecipe(seed, left_label) : recipe;
      std::vector<double> a;
      std::vector<std::string> names;
      for (const auto& [name, value] : source) {
        if (!IsMuscle(seed, name)) continue;
        names.push_back(name);
        a.push_back(value);
      }
      const auto key_example = std::find_if(examples.begin(), examples.end(),
                                            [&](const ExampleShape& x) { return x.label == key; });
      for (const std::string& name : Candidates(rig, key_example->offsets, area, key, names)) {
        names.push_back(name);
        a.push_back(0.05);  // off the lower bound, where a projected step could stall
      }
      activation_blocks[key] = a;
      activation_names[key] = names;
    }
    std::vector<std::string> names = activation_names[key];
    if (mirrored) {
      for (std::string& name : names) {
        if (!IsMidline(name)) name = MirrorName(name);
      }
    }
    fitted.push_back({e, *FindRecipeKey(seed, label), names, &activation_blocks[key]});
  }
  for (const Fitted& f : fitted) {
    const ExampleShape& example = examples[f.example];
    const ParamConfig recipe = *LabelRecipe(seed, example.label);
    ParamConfig others;
    for (const auto& [name, value] : recipe) {
      if (!IsMuscle(seed, name)) others.emplace_back(name, value);
    }
    const Positions fixed = RecipeShape(rig, others);
    std::vector<double> offset(3 * problem.vertices.size());
    double norm2 = 0.0;
    for (size_t i = 0; i < problem.vertices.size(); ++i) {
      const int v = problem.vertices[i];
      for (int c = 0; c < 3; ++c) {
        offset[3 * i + c] = fixed(v, c) - example.offsets(v, c);
        norm2 += example.offsets(v, c) * example.offsets(v, c);
      }
    }
    const double weight = 1.0 / std::sqrt(std::max(norm2 / problem.vertices.size(), 1e-12));
    std::vector<double> target_normal(problem.vertices.size(), 0.0);
    for (size_t i = 0; i < problem.vertices.size(); ++i) {
      const Vec3f t = example.offsets.row(problem.vertices[i]);
      if (t.norm() * area.mm_per_unit > 0.5) target_normal[i] = t.dot(problem.normals[i]);
    }
    std::vector<ExampleCost::Entry> entries;
    std::vector<int> blocks;
    // A muscle block's slot among this cost's parameter blocks, added on first use.
    auto slot_of = [&blocks](int b) {
      auto slot = std::find(blocks.begin(), blocks.end(), b);
      if (slot != blocks.end()) return static_cast<int>(slot - blocks.begin());
      blocks.push_back(b);
      return static_cast<int>(blocks.size()) - 1;
    };
    for (const std::string& name : f.names) {
      const int m = muscle_index(name);
      if (m < 0) throw Error("rig: recipe of '" + example.label + "': no muscle '" + name + "'");
      const auto [b, twin] = block_for(m);
      entries.push_back({slot_of(b), b, twin, {}});
    }
    // The passive tissue that the recipe's muscles drive.
    for (size_t m = 0; m < seed.muscles.size(); ++m) {
      if (std::find(f.names.begin(), f.names.end(), seed.muscles[m].name) != f.names.end())
        continue;  // named by the recipe itself
      std::vector<std::pair<int, double>> drivers;
      for (const auto& [driver, w] : seed.muscles[m].driven_by) {
        const auto j = std::find(f.names.begin(), f.names.end(), driver);
        if (j != f.names.end()) drivers.emplace_back(static_cast<int>(j - f.names.begin()), w);
      }
      if (drivers.empty()) continue;
      const auto [b, twin] = block_for(static_cast<int>(m));
      entries.push_back({slot_of(b), b, twin, std::move(drivers)});
    }
    std::vector<double*> parameter_blocks;
    for (int b : blocks) parameter_blocks.push_back(problem.blocks[b].x.data());
    parameter_blocks.push_back(f.activations->data());
    solver_problem.AddResidualBlock(new ExampleCost(&problem, entries, blocks, std::move(offset),
                                                    std::move(target_normal), weight),
                                    nullptr, parameter_blocks);
  }
  if (fitted.empty()) throw Error("no example has a recipe that moves a muscle of the rig");

  // The muscles (by their fitted block's muscle) that some fitted example defines.
  std::set<int> defined;
  for (const Fitted& f : fitted) {
    for (size_t j = 0; j < f.names.size(); ++j) {
      if ((*f.activations)[j] != 1.0) continue;
      const int m = muscle_index(f.names[j]);
      defined.insert(problem.blocks[problem.block_of[m].first].muscle);
      // Passive tissue is defined where a muscle that drives it is.
      for (size_t t = 0; t < seed.muscles.size(); ++t) {
        for (const auto& [driver, w] : seed.muscles[t].driven_by) {
          if (driver == f.names[j] && problem.block_of.count(static_cast<int>(t)))
            defined.insert(problem.blocks[problem.block_of[static_cast<int>(t)].first].muscle);
        }
      }
    }
  }
  // Bounds, fixed parameters and priors.
  for (Block& block : problem.blocks) {
    const MuscleSpec& m = seed.muscles[block.muscle];
    const std::vector<double>&lower = block.lower, &upper = block.upper;
    double* x = block.x.data();
    std::vector<int> constant;
    for (size_t i = 0; i < block.x.size(); ++i) {
      if (lower[i] == upper[i]) {
        constant.push_back(static_cast<int>(i));
        continue;
      }
      solver_problem.SetParameterLowerBound(x, static_cast<int>(i), lower[i]);
      solver_problem.SetParameterUpperBound(x, static_cast<int>(i), upper[i]);
    }
    if (block.twin < 0 && IsMidline(m.name)) {
      // A midline muscle stays on the midline: no sideways offset of its points.
      for (int i = 0; i < block.point_values; i += 3) constant.push_back(i);
    }
    std::sort(constant.begin(), constant.end());
    constant.erase(std::unique(constant.begin(), constant.end()), constant.end());
    if (!options.fit_geometry || !defined.count(block.muscle)) {
      // A muscle's geometry and strength are set by the shapes it defines (where its
      // activation is 1): elsewhere its activation and strength would trade off freely.
      solver_problem.SetParameterBlockConstant(x);
    } else if (!constant.empty()) {
      solver_problem.SetManifold(x, new ceres::SubsetManifold(block.x.size(), constant));
    }
    // A gentle pull of the attachments toward the seed's anatomy.
    const int points = block.point_values;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(points, block.x.size());
    for (int i = 0; i < points; ++i) A(i, i) = 2.0;
    const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(block.x.data(), block.x.size());
    solver_problem.AddResidualBlock(new ceres::NormalPrior(A, b), nullptr, x);
  }
  for (auto& [key, a] : activation_blocks) {
    const std::vector<std::string>& names = activation_names[key];
    double* x = a.data();
    if (a.empty()) continue;
    std::vector<int> constant;
    for (size_t j = 0; j < a.size(); ++j) {
      const MuscleSpec& m = seed.muscles[muscle_index(names[j])];
      if (a[j] == 1.0) {
        constant.push_back(static_cast<int>(j));
      } else {
        solver_problem.SetParameterLowerBound(x, static_cast<int>(j), m.min);
        solver_problem.SetParameterUpperBound(x, static_cast<int>(j), m.max);
      }
    }
    // A small pull of every activation toward 0 keeps the recipes sparse.
    solver_problem.AddResidualBlock(
        new ceres::NormalPrior(10.0 * Eigen::MatrixXd::Identity(a.size(), a.size()),
                               Eigen::VectorXd::Zero(a.size())),
        nullptr, x);
    if (constant.size() == a.size()) {
      solver_problem.SetParameterBlockConstant(x);
    } else if (!constant.empty()) {
      solver_problem.SetManifold(x, new ceres::SubsetManifold(a.size(), constant));
    }
  }

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = std::max(1, options.threads);
  solver.function_tolerance = 1e-9;
  solver.parameter_tolerance = 1e-10;
  Progress progress(options.progress);
  if (options.progress) solver.callbacks.push_back(&progress);
  ceres::Solver::Summary result;
  ceres::Solve(solver, &solver_problem, &result);
  out.summary.iterations = static_cast<int>(result.iterations.size()) - 1;
  out.summary.initial_cost = result.initial_cost;
  out.summary.final_cost = result.final_cost;
  out.summary.num_parameters = result.num_parameters;
  out.summary.num_residuals = result.num_residuals;
  out.summary.termination = ceres::TerminationTypeToString(result.termination_type);
  out.summary.message = result.message;

  // The calibrated spec: fitted muscles (twins mirrored), refitted recipes.
  out.spec = seed;
  for (const Block& block : problem.blocks) {
    std::vector<double> rounded(block.x.size());
    for (size_t i = 0; i < rounded.size(); ++i) rounded[i] = Round4(block.x[i]);
    MuscleSpec& m = out.spec.muscles[block.muscle];
    m = FromValues(m, rounded.data());
    if (block.twin >= 0) out.spec.muscles[block.twin] = Mirror(m);
  }
  // Each fitted example's recipe: its non-muscle entries as they were, its muscles' fitted
  // activations (those below 0.02 dropped).
  std::map<std::pair<bool, std::string>, std::map<std::string, float>> sided;
  for (const Fitted& f : fitted) {
    ParamConfig recipe;
    const ParamConfig seed_recipe = *LabelRecipe(seed, examples[f.example].label);
    for (const auto& [name, value] : seed_recipe) {
      if (!IsMuscle(seed, name)) recipe.emplace_back(name, value);
    }
    for (size_t j = 0; j < f.names.size(); ++j) {
      const float value = Round4((*f.activations)[j]);
      if (std::abs(value) >= 0.02f) recipe.emplace_back(f.names[j], value);
    }
    auto& table = f.key.arkit ? out.spec.arkit : out.spec.action_units;
    if (f.key.side == 0) {
      for (auto& [name, config] : table) {
        if (name == f.key.key) config = recipe;
      }
      continue;
    }
    // One side of an unsided entry: the two sides' fits make the whole entry (midline
    // muscles, halved in each side's recipe, add up).
    std::map<std::string, float>& whole = sided[{f.key.arkit, f.key.key}];
    for (const auto& [name, value] : recipe) {
      if (IsMuscle(seed, name) && IsMidline(name)) {
        whole[name] += value;
      } else if (IsMuscle(seed, name) || HasSide(name, f.key.side)) {
        whole[name] = value;
      } else if (!whole.count(name) || !IsMuscle(seed, name)) {
        whole[name] = 2.0f * value;  // a halved midline non-muscle entry
      }
    }
  }
  for (const auto& [key, whole] : sided) {
    auto& table = key.first ? out.spec.arkit : out.spec.action_units;
    for (auto& [name, config] : table) {
      if (name != key.second) continue;
      ParamConfig recipe;
      for (const auto& [param, seed_value] : config) {  // keep the file's order
        if (const auto it = whole.find(param); it != whole.end())
          recipe.emplace_back(param, it->second);
      }
      for (const auto& [param, value] : whole) {
        if (std::none_of(recipe.begin(), recipe.end(),
                         [&, key = param](const auto& entry) { return entry.first == key; })) {
          recipe.emplace_back(param, value);
        }
      }
      config = recipe;
    }
  }
  // Action units that are an ARKit shape take its calibrated recipe, both sides.
  for (const auto& [unit, shape] : kActionUnitShapes) {
    ParamConfig both;
    // Both sides' recipes: a midline muscle in each adds up.
    auto add = [&](const ParamConfig* config) {
      if (config == nullptr) return;
      for (const auto& [name, value] : *config) {
        if (!IsMuscle(seed, name)) continue;
        const auto it = std::find_if(both.begin(), both.end(), [key = name](const auto& entry) {
          return entry.first == key;
        });
        if (it == both.end()) {
          both.emplace_back(name, value);
        } else {
          it->second = Round4(it->second + value);
        }
      }
    };
    const ParamConfig* whole = Find(out.spec.arkit, shape);
    if (whole != nullptr) {
      add(whole);
    } else {
      add(Find(out.spec.arkit, std::string(shape) + "Left"));
      add(Find(out.spec.arkit, std::string(shape) + "Right"));
    }
    bool calibrated = false;
    for (const Fitted& f : fitted) {
      calibrated |=
          f.key.arkit && (f.key.key == shape || f.key.key == std::string(shape) + "Left" ||
                          f.key.key == std::string(shape) + "Right");
    }
    if (!calibrated || both.empty()) continue;
    for (auto& [name, config] : out.spec.action_units) {
      if (name != unit) continue;
      for (const auto& [param, value] : config) {
        if (!IsMuscle(seed, param)) both.emplace_back(param, value);
      }
      config = both;
    }
  }

  const Rig calibrated = Rig::Build(out.spec, head);
  const std::vector<ShapeReport> after = CompareWithExamples(calibrated, examples, area);
  for (size_t e = 0; e < after.size(); ++e) out.summary.shapes[e].after = after[e].before;
  out.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string RigCalibrationSummary::BriefReport() const {
  char line[512];
  std::snprintf(line, sizeof(line),
                "Rig calibration report: %d parameters, %d residuals; iterations: %d, initial "
                "cost: %.4e, final cost: %.4e, termination: %s, %.1f s",
                num_parameters, num_residuals, iterations, initial_cost, final_cost,
                termination.c_str(), seconds);
  return std::string(line) + (message.empty() ? "" : "\n  " + message);
}

std::string RigCalibrationSummary::Table() const {
  std::string out =
      "shape                 rms mm before/after  cosine before/after  magnitude  landmarks  "
      "worst landmark (mm / tolerance)      normal sign  pass\n";
  char line[512];
  for (const ShapeReport& s : shapes) {
    if (!s.modelled) {
      std::snprintf(line, sizeof(line), "%-21s not modelled (the rig has no recipe for it)\n",
                    s.label.c_str());
      out += line;
      continue;
    }
    const ShapeComparison& a = s.after;
    std::snprintf(line, sizeof(line),
                  "%-21s %6.2f / %-6.2f       %5.2f / %-5.2f        %5.2fx     %2d/%-2d      "
                  "%-24s %4.1f / %-4.1f  %5.0f%%       %s\n",
                  s.label.c_str(), s.before.rms_error_mm, a.rms_error_mm, s.before.cosine, a.cosine,
                  a.magnitude, a.landmarks_within, a.landmarks_moved,
                  a.worst_landmark.empty() ? "-" : a.worst_landmark.c_str(), a.worst_landmark_mm,
                  a.worst_tolerance_mm, 100.0 * a.normal_agreement, a.Passes() ? "yes" : "no");
    out += line;
  }
  return out;
}

}  // namespace facies
