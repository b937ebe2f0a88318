// model and rig (and calibrate): the built-in head, the morphable identity, Parke's
// conformation, the rig and its parameters, expressions, example shapes and the calibration.
#include "facies/rig/rig.h"

#include <pybind11/eigen.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "common.h"
#include "facies/model/conformation.h"
#include "facies/model/ict_head.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/example_shapes.h"
#include "facies/rig/expressions.h"
#include "facies/rig/pose_catalog.h"
#include "facies/rig/rig_spec.h"
#if FACIES_WITH_CALIBRATE
#include "facies/calibrate/rig_calibration.h"
#endif
#include "python_types.h"

namespace facies::python {

namespace {

constexpr const char* kPositionsCapsule = "facies.Positions";

void DeletePositions(PyObject* capsule) {
  delete static_cast<Positions*>(PyCapsule_GetPointer(capsule, kPositionsCapsule));
}

// An (n, 3) array owning `positions` through a named capsule, so that Rig.deform(out=...) can
// recognise its own buffers and deform straight into them.
py::array_t<float> OwnPositions(Positions positions) {
  auto* heap = new Positions(std::move(positions));
  py::capsule owner(heap, kPositionsCapsule, &DeletePositions);
  const std::vector<py::ssize_t> shape = {heap->rows(), 3};
  return py::array_t<float>(shape, CStrides<float>(shape), heap->data(), owner);
}

// The Positions behind an array that OwnPositions made (and that still spans all of it), or
// nullptr.
Positions* OwnedPositions(const py::array& array) {
  PyObject* base = py::detail::array_proxy(array.ptr())->base;
  if (base == nullptr || !PyCapsule_IsValid(base, kPositionsCapsule)) return nullptr;
  auto* positions = static_cast<Positions*>(PyCapsule_GetPointer(base, kPositionsCapsule));
  const bool whole = array.ndim() == 2 && array.shape(0) == positions->rows() &&
                     array.shape(1) == 3 && array.data() == positions->data() &&
                     (array.flags() & py::array::c_style) && array.writeable();
  return whole ? positions : nullptr;
}

// The (V, 3) float32 C-contiguous writeable array `out`, checked against the rig.
py::array CheckedOut(const Rig& rig, const py::object& out) {
  using Floats = py::array_t<float, py::array::c_style>;
  const bool floats = Floats::check_(out);
  py::array array = floats ? py::reinterpret_borrow<py::array>(out) : py::array();
  const bool ok = floats && array.ndim() == 2 && array.shape(0) == rig.rest().NumVertices() &&
                  array.shape(1) == 3 && array.writeable();
  if (!ok) {
    throw Error("out: expected a writeable C-contiguous float32 array of shape (" +
                std::to_string(rig.rest().NumVertices()) + ", 3)");
  }
  return array;
}

void DeformInto(const Rig& rig, const RigParams& params, Positions* positions,
                const std::shared_ptr<SharedPool>& pool) {
  std::unique_lock<std::mutex> stages = StageLock(rig);
  if (pool) {
    std::lock_guard<std::mutex> lock(pool->mutex);
    rig.Deform(params, positions, &pool->pool);
  } else {
    rig.Deform(params, positions);
  }
}

RigParams CheckedParams(const Rig& rig, const py::handle& values) {
  RigParams params{ParamsOf(rig, values)};
  rig.CheckParams(params);
  return params;
}

// The same into this thread's buffer, which keeps its memory from call to call: what the
// per-frame path (deform) uses, so that it allocates nothing for its parameters.
const RigParams& CheckedParamsScratch(const Rig& rig, const py::handle& values) {
  thread_local RigParams params;
  ParamsInto(rig, values, &params.values);
  rig.CheckParams(params);
  return params;
}

py::array_t<float> ParamsArray(RigParams params) {
  const py::ssize_t n = static_cast<py::ssize_t>(params.values.size());
  return Own<float>(std::move(params.values), {n});
}

PoseCatalog CatalogFromString(const std::string& name) {
  if (name == "action_units" || name == "au") return PoseCatalog::kActionUnits;
  if (name == "emotions") return PoseCatalog::kEmotions;
  if (name == "arkit") return PoseCatalog::kArkit;
  if (name == "visemes") return PoseCatalog::kVisemes;
  if (name == "params") return PoseCatalog::kParams;
  throw Error("catalog '" + name +
              "': expected one of action_units, emotions, arkit, visemes, params");
}

py::dict ConfigTable(const std::vector<std::pair<std::string, ParamConfig>>& table) {
  py::dict out;
  for (const auto& [name, config] : table) {
    py::dict entry;
    for (const auto& [param, value] : config) entry[py::str(param)] = value;
    out[py::str(name)] = entry;
  }
  return out;
}

std::mutex stage_mutex;

}  // namespace

void ParamsInto(const Rig& rig, const py::handle& values, std::vector<float>* params) {
  const size_t count = rig.params().size();
  // The fast path: a float32 C-contiguous array, as rig.neutral() and sampled frames are.
  using Floats = py::array_t<float, py::array::c_style>;
  if (Floats::check_(values)) {
    const auto array = py::reinterpret_borrow<Floats>(values);
    if (array.ndim() == 1 && static_cast<size_t>(array.shape(0)) == count) {
      params->assign(array.data(), array.data() + count);
      return;
    }
  }
  if (py::isinstance<py::dict>(values)) {
    params->assign(count, 0.0f);
    for (const auto& [key, value] : values.cast<py::dict>()) {
      const std::string name = py::str(key);
      const int index = rig.FindParam(name);
      if (index < 0) throw Error("params: the rig has no parameter '" + name + "'");
      (*params)[index] = value.cast<float>();
    }
    return;
  }
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!array || array.ndim() != 1) {
    throw Error("params: expected a 1-D array of " + std::to_string(count) +
                " floats (Rig.param_names order) or a {name: value} dict");
  }
  if (static_cast<size_t>(array.shape(0)) != count) {
    throw Error("params: got " + std::to_string(array.shape(0)) + " rig parameters, the rig has " +
                std::to_string(count));
  }
  params->assign(array.data(), array.data() + array.size());
}

std::vector<float> ParamsOf(const Rig& rig, const py::handle& values) {
  std::vector<float> params;
  ParamsInto(rig, values, &params);
  return params;
}

std::unique_lock<std::mutex> StageLock(const Rig& rig) {
  if (rig.skin_stages().empty()) return {};
  return std::unique_lock<std::mutex>(stage_mutex);
}

void BindModel(py::module_& m) {
  m.def(
      "builtin_head",
      [](const py::object& data_dir) {
        py::gil_scoped_release release;
        return data_dir.is_none() ? LoadBuiltinHead()
                                  : LoadBuiltinHead(data_dir.cast<std::filesystem::path>());
      },
      py::arg("data_dir") = py::none(),
      "The built-in ICT-FaceKit head: 26,719 vertices in centimetres (+y up, +z forward, +x "
      "toward the subject's left), per-corner UVs, 12 materials, 24 parts and 68 landmarks "
      "(Multi-PIE order).");

  py::class_<MorphableHead, std::shared_ptr<MorphableHead>>(
      m, "MorphableHead",
      "The morphable identity model of the built-in head: neutral + sum_k w_k * mode_k, the "
      "ICT-FaceKit's 100 identity modes (Li et al. 2020); w_k ~ N(0, 1).")
      .def(py::init([](const py::object& data_dir) {
             py::gil_scoped_release release;
             return std::make_shared<MorphableHead>(
                 data_dir.is_none() ? MorphableHead::Load()
                                    : MorphableHead::Load(data_dir.cast<std::filesystem::path>()));
           }),
           py::arg("data_dir") = py::none(),
           "Loads the neutral head and identity_modes.f32 (from data_dir(), by default).")
      .def_property_readonly("num_modes", &MorphableHead::NumModes)
      .def_property_readonly("neutral", &MorphableHead::neutral, "The neutral head (a copy).")
      .def_property_readonly(
          "modes",
          [](py::object self) {
            const Eigen::MatrixXf& modes = self.cast<const MorphableHead&>().modes();
            // Column-major 3V x K: a Fortran-order view.
            return py::array_t<float>({modes.rows(), modes.cols()},
                                      {static_cast<py::ssize_t>(sizeof(float)),
                                       static_cast<py::ssize_t>(sizeof(float) * modes.rows())},
                                      modes.data(), self);
          },
          "(3V, K) float32 view (no copy): column k is mode k in cm per unit weight, xyz of "
          "vertex 0, then vertex 1, ...")
      .def(
          "sample_weights",
          [](const MorphableHead& model, uint64_t seed, float scale) {
            Eigen::VectorXf w = model.SampleWeights(seed, scale);
            const py::ssize_t n = w.size();
            return Own<float>(std::move(w), {n});
          },
          py::arg("seed"), py::arg("scale") = 1.0f,
          "(K,) weights from N(0, scale^2), the same for a seed on every platform.")
      .def(
          "apply",
          [](const MorphableHead& model, const py::object& weights) {
            const std::vector<float> w = ToFloats(weights, "weights");
            const Eigen::VectorXf v = Eigen::Map<const Eigen::VectorXf>(w.data(), w.size());
            py::gil_scoped_release release;
            return model.Apply(v);
          },
          py::arg("weights"),
          "The neutral head with identity weights applied (fewer than K: the rest 0). Raises "
          "facies.Error for too many or non-finite weights.")
      .def(
          "sample",
          [](const MorphableHead& model, uint64_t seed, float scale) {
            py::gil_scoped_release release;
            return model.Sample(seed, scale);
          },
          py::arg("seed"), py::arg("scale") = 1.0f, "apply(sample_weights(seed, scale)).");

  py::class_<ConformationParam>(m, "ConformationParam",
                                "One of Parke's conformation parameters: scales are factors "
                                "(neutral 1), offsets in face-scale units (neutral 0).")
      .def_readonly("name", &ConformationParam::name)
      .def_readonly("min", &ConformationParam::min)
      .def_readonly("max", &ConformationParam::max)
      .def_readonly("neutral", &ConformationParam::neutral)
      .def_readonly("description", &ConformationParam::description)
      .def("__repr__", [](const ConformationParam& p) {
        return "<facies.ConformationParam '" + p.name + "'>";
      });
  m.def("conformation_params", &ConformationParams,
        "Parke's conformation parameters (Parke 1974), in `facies head --list-params` order.");
  m.def(
      "apply_conformation",
      [](const Mesh& head, const py::object& values) {
        std::vector<std::pair<std::string, float>> list;
        if (py::isinstance<py::dict>(values)) {
          for (const auto& [k, v] : values.cast<py::dict>()) {
            list.emplace_back(py::str(k), v.cast<float>());
          }
        } else {
          list = values.cast<std::vector<std::pair<std::string, float>>>();
        }
        py::gil_scoped_release release;
        return ApplyConformation(head, list);
      },
      py::arg("head"), py::arg("values"),
      "The head with conformation parameters applied in order ({name: value} or [(name, "
      "value)]). Raises facies.Error for an unknown name, a value out of range or a head "
      "without the 68 landmarks.");
  m.def(
      "conformation_region",
      [](const Mesh& head, const std::string& name) {
        std::vector<float> w = ConformationRegion(head, name);
        const py::ssize_t n = static_cast<py::ssize_t>(w.size());
        return Own<float>(std::move(w), {n});
      },
      py::arg("head"), py::arg("name"), "(V,) float32: the weight 0..1 it moves each vertex by.");
}

void BindRig(py::module_& m) {
  py::class_<RigSpec>(m, "RigSpec",
                      "A rig file: muscles, jaw, eyes, head and direct parameters written "
                      "against named landmarks and the face scale (docs/formats.md).")
      .def_static("default", &DefaultRigSpec,
                  "The default rig of the built-in head (data/rigs/ict_default.json).")
      .def_static("read", &ReadRigSpec, py::arg("path"),
                  "Reads a rig file; raises facies.Error naming the file, muscle and field.")
      .def_static("parse", &ParseRigSpec, py::arg("text"), py::arg("source") = "rig.json",
                  "Parses rig-file text; `source` names it in errors.")
      .def("to_json", &FormatRigSpec, "The rig file's text (parse() reads back the same spec).")
      .def_readwrite("name", &RigSpec::name)
      .def_property_readonly("muscle_names",
                             [](const RigSpec& spec) {
                               std::vector<std::string> names;
                               for (const MuscleSpec& muscle : spec.muscles)
                                 names.push_back(muscle.name);
                               return names;
                             })
      .def_property_readonly(
          "action_units", [](const RigSpec& s) { return ConfigTable(s.action_units); },
          "{'12': {param: value at full intensity}} (a copy).")
      .def_property_readonly(
          "arkit", [](const RigSpec& s) { return ConfigTable(s.arkit); },
          "{'jawOpen': {param: value}} (a copy).")
      .def_property_readonly(
          "visemes", [](const RigSpec& s) { return ConfigTable(s.visemes); },
          "{'PP': {param: value}} (a copy).")
      .def_readonly("groups", &RigSpec::groups, "[(group, [param names])].")
      .def("__eq__",
           [](const RigSpec& a, const RigSpec& b) { return FormatRigSpec(a) == FormatRigSpec(b); });

  py::class_<Rig, std::shared_ptr<Rig>>(
      m, "Rig",
      "A rig fitted to one head: muscles (Waters 1987 linear, sphincter, ...), Parke's direct "
      "parameters, jaw, tongue, lids, gaze and head, precomputed so that a deformation touches "
      "only the vertices that move and allocates nothing.")
      .def(py::init([](const py::object& spec, const py::object& mesh) {
             const RigSpec rig_spec = spec.is_none() ? DefaultRigSpec() : spec.cast<RigSpec>();
             const Mesh head = mesh.is_none() ? LoadBuiltinHead() : mesh.cast<Mesh>();
             py::gil_scoped_release release;
             return std::make_shared<Rig>(Rig::Build(rig_spec, head));
           }),
           py::arg("spec") = py::none(), py::arg("mesh") = py::none(),
           "Fits `spec` (RigSpec.default()) to `mesh` (the built-in head), which needs the "
           "landmarks the spec names. Raises facies.Error naming the muscle and field.")
      .def_property_readonly(
          "param_names",
          [](const Rig& rig) {
            std::vector<std::string> names;
            for (const RigParam& p : rig.params()) names.push_back(p.name);
            return names;
          },
          "Names of the P parameters, in order: muscles, jaw, tongue, eyes, head, direct.")
      .def_property_readonly(
          "limits",
          [](const Rig& rig) {
            Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor> limits(rig.params().size(), 2);
            for (size_t i = 0; i < rig.params().size(); ++i) {
              limits(i, 0) = rig.params()[i].min;
              limits(i, 1) = rig.params()[i].max;
            }
            const py::ssize_t n = limits.rows();
            return Own<float>(std::move(limits), {n, 2});
          },
          "(P, 2) float32 [min, max] of each parameter; every parameter rests at 0.")
      .def_property_readonly("num_params", [](const Rig& rig) { return rig.params().size(); })
      .def_property_readonly("num_vertices",
                             [](const Rig& rig) { return rig.rest().NumVertices(); })
      .def_property_readonly(
          "param_layout",
          [](const Rig& rig) {
            std::vector<std::tuple<std::string, int, int>> layout;
            for (const RigParamRange& r : rig.param_layout()) {
              layout.emplace_back(r.stage, r.first, r.count);
            }
            return layout;
          },
          "[(stage, first, count)]: where each stage's parameters lie.")
      .def("find_param", &Rig::FindParam, py::arg("name"), "Index of a parameter, or -1.")
      .def(
          "neutral", [](const Rig& rig) { return ParamsArray(rig.Neutral()); },
          "(P,) float32 zeros: every parameter at rest.")
      .def(
          "params",
          [](const Rig& rig, const py::object& values) {
            return ParamsArray(RigParams{ParamsOf(rig, values)});
          },
          py::arg("values"), "(P,) float32 from a {name: value} dict (others at rest) or an array.")
      .def(
          "check_params",
          [](const Rig& rig, const py::object& values) { CheckedParams(rig, values); },
          py::arg("params"),
          "Raises facies.Error naming the first parameter outside its range (or a wrong "
          "count).")
      .def(
          "deform",
          [](const Rig& rig, const py::handle& values, const py::object& out,
             const std::shared_ptr<SharedPool>& pool) -> py::object {
            const RigParams& params = CheckedParamsScratch(rig, values);
            if (out.is_none()) {
              Positions positions;
              {
                py::gil_scoped_release release;
                DeformInto(rig, params, &positions, pool);
              }
              return OwnPositions(std::move(positions));
            }
            py::array array = CheckedOut(rig, out);
            if (Positions* own = OwnedPositions(array)) {
              py::gil_scoped_release release;
              DeformInto(rig, params, own, pool);
            } else {
              thread_local Positions scratch;
              py::gil_scoped_release release;
              DeformInto(rig, params, &scratch, pool);
              std::memcpy(array.mutable_data(), scratch.data(), scratch.size() * sizeof(float));
            }
            return out;
          },
          py::arg("params"), py::arg("out") = py::none(), py::arg("pool") = py::none(),
          R"(The posed positions, (V, 3) float32 in mesh units (the built-in head: cm).

params: (P,) floats in Rig.param_names order (muscle contractions, jaw, ...; each in its
  Rig.limits range, rest 0), or a {name: value} dict. Raises facies.Error for a wrong count
  or a value outside its range.
out: an array a previous deform returned (deformed in place: no copy, no allocation) or any
  writeable C-contiguous float32 (V, 3) array (filled with one copy). Returned.
pool: a facies.ThreadPool to deform vertex ranges in parallel (the same result).
Releases the GIL: threads may deform concurrently. Geometric stages (muscles, direct
parameters, tongue and jaw, lids and eyes, head), then the skin stages (physics).)")
      .def(
          "deform_many",
          [](const Rig& rig, const py::object& batch, const std::shared_ptr<SharedPool>& pool,
             const py::object& progress) {
            auto array =
                py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(batch);
            const size_t p = rig.params().size();
            if (!array || array.ndim() != 2 || static_cast<size_t>(array.shape(1)) != p) {
              throw Error("params: expected an (N, " + std::to_string(p) + ") array");
            }
            const py::ssize_t n = array.shape(0);
            std::vector<RigParams> frames(n);
            for (py::ssize_t f = 0; f < n; ++f) {
              frames[f].values.assign(array.data(f, 0), array.data(f, 0) + p);
              try {
                rig.CheckParams(frames[f]);
              } catch (const Error& e) {
                throw Error("params[" + std::to_string(f) + "]: " + e.what());
              }
            }
            const auto report = Callback<int, int>(progress);
            const py::ssize_t v = rig.rest().NumVertices();
            std::vector<float> out(static_cast<size_t>(n) * v * 3);
            {
              py::gil_scoped_release release;
              Positions positions;
              if (report) report(0, static_cast<int>(n));
              for (py::ssize_t f = 0; f < n; ++f) {
                DeformInto(rig, frames[f], &positions, pool);
                std::memcpy(out.data() + f * v * 3, positions.data(), v * 3 * sizeof(float));
                if (report) report(static_cast<int>(f + 1), static_cast<int>(n));
              }
            }
            return Own<float>(std::move(out), {n, v, 3});
          },
          py::arg("params"), py::arg("pool") = py::none(), py::arg("progress") = py::none(),
          "(N, P) parameters -> (N, V, 3) float32 positions, one deform per row (GIL "
          "released). progress(done, total) is called before the first and after each.")
      .def(
          "pose",
          [](const Rig& rig, const py::object& values) {
            const RigParams params = CheckedParams(rig, values);
            py::gil_scoped_release release;
            std::unique_lock<std::mutex> stages = StageLock(rig);
            return rig.Pose(params);
          },
          py::arg("params"), "deform() into a copy of the rest mesh (a Mesh).")
      .def_property_readonly(
          "rest_vertices",
          [](py::object self) {
            const Mesh& rest = self.cast<const Rig&>().rest();
            return View<float>(rest.positions.data(), {rest.NumVertices(), 3}, self, false);
          },
          "(V, 3) float32 rest positions, a read-only view (no copy).")
      .def_property_readonly(
          "rest", [](const Rig& rig) { return rig.rest(); }, "The rest mesh (a copy).")
      .def(
          "restrict",
          [](const Rig& rig, const std::vector<int32_t>& vertices) {
            for (size_t i = 0; i < vertices.size(); ++i) {
              if (vertices[i] < 0 || vertices[i] >= rig.rest().NumVertices() ||
                  (i > 0 && vertices[i] <= vertices[i - 1])) {
                throw Error("vertices: expected sorted, unique indices in [0, " +
                            std::to_string(rig.rest().NumVertices()) + ")");
              }
            }
            return std::make_shared<Rig>(rig.Restrict(vertices));
          },
          py::arg("vertices"),
          "This rig on a few of its vertices only (sorted, unique): the same parameters and "
          "geometric stages, exact, at the cost of those vertices alone (what solvers that pose "
          "a rig many times use). Its rest mesh has positions only; no skin stages.")
      .def(
          "copy", [](const Rig& rig) { return std::make_shared<Rig>(rig); },
          "A copy (it shares the skin stages added so far; stages added later are its own).")
      .def_property_readonly("face_scale", &Rig::face_scale,
                             "The inter-ocular distance in mesh units: the unit of rig lengths.")
      .def_property_readonly("spec", &Rig::spec, "The rig file it was built from (a copy).")
      .def_property_readonly("num_influences", &Rig::NumInfluences,
                             "(vertex, muscle) pairs that move: the work of one deformation.")
      .def(
          "resolve",
          [](const Rig& rig, const std::string& name) { return ResolveExpression(rig, name); },
          py::arg("name"),
          "[(param index, weight at value 1)] that an expression name moves: a parameter, "
          "'au:12' / 'au:L12', 'emotion:happiness' or 'arkit:jawOpen'. Raises facies.Error "
          "with close matches.")
      .def(
          "expression",
          [](const Rig& rig, const py::object& action_units, const py::object& emotions,
             const py::object& arkit, const py::object& visemes, const py::object& params) {
            ExpressionBuilder builder(rig);
            if (!action_units.is_none()) {
              for (const py::handle unit : action_units) {
                if (py::isinstance<py::tuple>(unit)) {
                  const auto t = unit.cast<py::tuple>();
                  builder.AddActionUnit(ParseActionUnit(py::str(t[0]).cast<std::string>(),
                                                        py::str(t[1]).cast<std::string>()));
                } else {
                  builder.AddActionUnit(ParseActionUnit(py::str(unit).cast<std::string>(), "1"));
                }
              }
            }
            auto each = [](const py::object& table, auto add) {
              if (table.is_none()) return;
              for (const auto& [k, v] : table.cast<py::dict>()) {
                add(py::str(k).cast<std::string>(), py::cast<float>(v));
              }
            };
            each(emotions, [&](const std::string& name, float value) {
              builder.AddEmotion(EmotionFromString(name), value);
            });
            each(arkit, [&](const std::string& n, float v) { builder.AddArkit(n, v); });
            each(visemes, [&](const std::string& n, float v) { builder.AddViseme(n, v); });
            each(params, [&](const std::string& n, float v) { builder.AddParam(n, v); });
            return ParamsArray(builder.Finish());
          },
          py::arg("action_units") = py::none(), py::arg("emotions") = py::none(),
          py::arg("arkit") = py::none(), py::arg("visemes") = py::none(),
          py::arg("params") = py::none(),
          R"((P,) float32 parameters of an expression: contributions add, then each is clamped
to its range.

action_units: FACS units (Ekman and Friesen 1978) as '12', 'L12', 'AU12' (intensity 1) or
  ('12', '0.6') / ('R12', 'C') with an intensity or FACS letter A-E.
emotions: {'happiness': 0.8} (EMFACS prototypes). arkit: {'jawOpen': 0.5} (ARKit's 52).
visemes: {'PP': 1.0} (the 15 Meta visemes). params: {'jaw_open': 0.3}.)")
      .def(
          "catalog",
          [](const Rig& rig, const std::string& catalog, const std::vector<std::string>& names) {
            std::vector<std::pair<std::string, py::array_t<float>>> out;
            for (NamedPose& pose : CatalogPoses(rig, CatalogFromString(catalog), names)) {
              out.emplace_back(pose.label, ParamsArray(std::move(pose.params)));
            }
            return out;
          },
          py::arg("catalog"), py::arg("names") = std::vector<std::string>{},
          "[(label, (P,) params)] of a catalogue: 'action_units', 'emotions', 'arkit', "
          "'visemes' or 'params' (all, or the `names` given).")
      .def("__repr__", [](const Rig& rig) {
        return "<facies.Rig: " + std::to_string(rig.params().size()) + " parameters, " +
               std::to_string(rig.rest().NumVertices()) + " vertices>";
      });

  // The C++ side of bench/python/deform_bench.py, timed in the same process: the median
  // seconds of one Rig::Deform into a buffer of the right size (no Python in the loop).
  m.def(
      "_time_deform",
      [](const Rig& rig, const py::handle& values, int calls) {
        const RigParams params = CheckedParams(rig, values);
        std::vector<double> seconds(std::max(calls, 1));
        py::gil_scoped_release release;
        thread_local Positions positions;  // sized by the first call, then reused
        if (positions.rows() != rig.rest().NumVertices()) rig.Deform(params, &positions);
        for (double& s : seconds) {
          const auto start = std::chrono::steady_clock::now();
          rig.Deform(params, &positions);
          s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        }
        std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
        return seconds[seconds.size() / 2];
      },
      py::arg("rig"), py::arg("params"), py::arg("calls"),
      "Benchmark helper: the median seconds of one C++ Rig::Deform over `calls` calls.");

  m.def(
      "emotions",
      [] {
        std::vector<std::string> names;
        for (Emotion e : kEmotions) names.emplace_back(ToString(e));
        return names;
      },
      "The emotion names (EMFACS prototypes): neutral, happiness, sadness, ...");
  m.def(
      "emotion_action_units",
      [](const std::string& name, float intensity) {
        std::vector<std::tuple<int, float, std::string>> units;
        for (const ActionUnit& u : EmotionActionUnits(EmotionFromString(name), intensity)) {
          units.emplace_back(u.number, u.intensity, u.side ? std::string(1, u.side) : "");
        }
        return units;
      },
      py::arg("emotion"), py::arg("intensity") = 1.0f,
      "[(AU number, intensity, side 'L'/'R'/'')] of an emotion's EMFACS prototype.");
  m.def("arkit_names", &ArkitBlendshapeNames, "ARKit's 52 blendshape names, in ARKit's order.");
  m.def("viseme_names", &VisemeNames, "The 15 visemes of the Meta set: sil PP FF TH DD ...");
  m.def(
      "action_unit_numbers",
      [] { return std::vector<int>(kFacsActionUnits.begin(), kFacsActionUnits.end()); },
      "The FACS action units every rig defines.");

  py::class_<ExampleShape>(m, "ExampleShape",
                           "A measured expression: a label and (V, 3) offsets from the rest.")
      .def(py::init([](const std::string& label, const py::object& offsets) {
             return ExampleShape{label, ToPositions(offsets, "offsets")};
           }),
           py::arg("label"), py::arg("offsets"))
      .def_readonly("label", &ExampleShape::label)
      .def_property_readonly(
          "offsets",
          [](py::object self) {
            const ExampleShape& shape = self.cast<const ExampleShape&>();
            return View<float>(shape.offsets.data(), {shape.offsets.rows(), 3}, self, false);
          },
          "(V, 3) float32 offsets (read-only view).");
  m.def(
      "read_example_shapes",
      [](const std::filesystem::path& path, const Mesh& rest) {
        py::gil_scoped_release release;
        return ReadExampleShapes(path, rest);
      },
      py::arg("path"), py::arg("rest"),
      "Example shapes for `rest`: a shape index (.json + .f32, the ICT-FaceKit layout) or a "
      "folder of <label>.obj|.ply|.gltf|.glb meshes.");

#if FACIES_WITH_CALIBRATE
  py::class_<RigCalibrationSummary>(m, "RigCalibrationSummary")
      .def_readonly("iterations", &RigCalibrationSummary::iterations)
      .def_readonly("initial_cost", &RigCalibrationSummary::initial_cost)
      .def_readonly("final_cost", &RigCalibrationSummary::final_cost)
      .def_readonly("seconds", &RigCalibrationSummary::seconds)
      .def_readonly("termination", &RigCalibrationSummary::termination)
      .def("brief_report", &RigCalibrationSummary::BriefReport)
      .def("table", &RigCalibrationSummary::Table, "The per-shape table, before and after.");
  m.def(
      "calibrate_rig",
      [](const RigSpec& seed, const Mesh& head, const std::vector<ExampleShape>& examples,
         int max_iterations, int threads, float attachment_travel, bool fit_geometry,
         const py::object& progress) {
        RigCalibrationOptions options;
        options.max_iterations = max_iterations;
        options.threads = threads;
        options.attachment_travel = attachment_travel;
        options.fit_geometry = fit_geometry;
        options.progress = Callback<int, double>(progress);
        py::gil_scoped_release release;
        CalibratedRig result = CalibrateRig(seed, head, examples, options);
        return std::make_pair(std::move(result.spec), std::move(result.summary));
      },
      py::arg("seed"), py::arg("head"), py::arg("examples"), py::arg("max_iterations") = 100,
      py::arg("threads") = 1, py::arg("attachment_travel") = 0.12f, py::arg("fit_geometry") = true,
      py::arg("progress") = py::none(),
      R"(Fits a rig's muscles and each label's recipe to measured example shapes (Ceres, with
anatomical priors): returns (RigSpec, RigCalibrationSummary). attachment_travel in face-scale
units; progress(iteration, cost) after each iteration. Deterministic; GIL released.)");
  m.def(
      "rig_shape_for_label",
      [](const Rig& rig, const std::string& label) -> py::object {
        std::optional<Positions> shape = RigShapeForLabel(rig, label);
        if (!shape) return py::none();
        const py::ssize_t n = shape->rows();
        return Own<float>(std::move(*shape), {n, 3});
      },
      py::arg("rig"), py::arg("label"),
      "(V, 3) float32 posed minus rest for a label (as its example is measured), or None.");
#endif
}

}  // namespace facies::python
