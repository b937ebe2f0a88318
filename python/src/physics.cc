// physics: Lee, Terzopoulos and Waters' layered tissue as a rig's skin stage.
#include <filesystem>

#include "common.h"
#include "facies/core/mesh.h"
#include "facies/physics/physics_config.h"
#include "facies/physics/tissue_stage.h"
#include "facies/rig/rig.h"

namespace facies::python {

namespace {

const char* ToString(TissueIntegrator integrator) {
  switch (integrator) {
    case TissueIntegrator::kStatic:
      return "static";
    case TissueIntegrator::kImplicit:
      return "implicit";
    case TissueIntegrator::kSymplectic:
      return "symplectic";
  }
  return "static";
}

TissueIntegrator IntegratorFromString(const std::string& name) {
  if (name == "static") return TissueIntegrator::kStatic;
  if (name == "implicit") return TissueIntegrator::kImplicit;
  if (name == "symplectic") return TissueIntegrator::kSymplectic;
  throw Error("integrator '" + name + "': expected static, implicit or symplectic");
}

}  // namespace

void BindPhysics(py::module_& m) {
  py::class_<PhysicsConfig>(m, "PhysicsConfig",
                            "How the tissue physics is set up and stepped (docs/physics.md).")
      .def(py::init<>())
      .def_static("from_json", &PhysicsConfigFromJson, py::arg("text"),
                  py::arg("source") = "physics.json",
                  "Parses {\"facies_physics\": 1, ...}; raises facies.Error naming the field.")
      .def_static("read", &ReadPhysicsConfig, py::arg("path"))
      .def_property(
          "integrator", [](const PhysicsConfig& c) { return std::string(ToString(c.integrator)); },
          [](PhysicsConfig& c, const std::string& name) {
            c.integrator = IntegratorFromString(name);
          },
          "'static' (each frame at rest, the default), 'implicit' (backward Euler) or "
          "'symplectic' (semi-implicit Euler, Lee et al. 1995).")
      .def_readwrite("substeps", &PhysicsConfig::substeps,
                     "Steps per animation frame; 0: by the integrator.")
      .def_readwrite("static_iterations", &PhysicsConfig::static_iterations)
      .def_readwrite("sequence_iterations", &PhysicsConfig::sequence_iterations)
      .def_readwrite("static_tolerance_mm", &PhysicsConfig::static_tolerance_mm);

  py::class_<TissueStage, std::shared_ptr<TissueStage>>(
      m, "TissueStage",
      "The layered tissue under a rig's face (Lee, Terzopoulos and Waters 1995), simulated "
      "after the rig's geometric stages; its epidermis replaces the skin it covers.")
      .def_property_readonly(
          "num_columns", [](const TissueStage& s) { return s.simulation().mesh().NumColumns(); })
      .def_property_readonly("num_nodes",
                             [](const TissueStage& s) { return s.simulation().mesh().NumNodes(); })
      .def_property_readonly("last_iterations", &TissueStage::last_iterations,
                             "The last pose's static iterations, or a frame's steps.")
      .def_property_readonly("substeps", &TissueStage::substeps)
      .def_property_readonly(
          "node_positions",
          [](py::object self) {
            const Positions& x = self.cast<const TissueStage&>().simulation().positions();
            return View<float>(x.data(), {x.rows(), 3}, self, false);
          },
          "(nodes, 3) float32 node positions, mesh units (read-only view).");

  m.def(
      "add_tissue_physics",
      [](Rig& rig, const py::object& config) {
        const PhysicsConfig c = config.is_none() ? PhysicsConfig{} : config.cast<PhysicsConfig>();
        // A restricted rig (Rig.restrict) keeps positions only, and BuildTissueMesh reads the
        // face regions of every vertex: refuse it here rather than let the library crash.
        const Mesh& head = rig.rest();
        if (head.NumFaces() == 0 || head.uv_layout() == UvLayout::kNone ||
            rig.regions().fixed.size() != static_cast<size_t>(head.NumVertices())) {
          throw Error(
              "tissue physics: the rig's head has no textured skin (a restricted rig has "
              "positions only)");
        }
        py::gil_scoped_release release;
        return AddTissuePhysics(&rig, c);
      },
      py::arg("rig"), py::arg("config") = py::none(),
      "Builds the tissue under the rig's face and adds it as a skin stage: every deform, pose, "
      "sampled export and video then goes through it. Returns the stage. Posing such a rig is "
      "serialised across threads (the simulation keeps state between frames).");
}

}  // namespace facies::python
