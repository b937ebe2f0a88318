// render: the offscreen renderer (OpenGL through EGL, or the CPU rasterizer) drawing meshes into
// (H, W, 3) uint8 arrays; pose sheets; videos of animations.
#include <pybind11/eigen.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "common.h"
#include "facies/render/animation_video.h"
#include "facies/render/contact_sheet.h"
#include "facies/render/renderer.h"
#include "facies/rig/rig.h"
#include "python_types.h"

namespace facies::python {

namespace {

// A renderer (one GL context) with the lock that keeps it to one thread at a time.
struct PyRenderer {
  PyRenderer(RenderBackend backend, int threads) : renderer(backend, threads) {}
  Renderer renderer;
  std::mutex mutex;
};

RenderOptions Options(int width, int height, const std::string& shading, const std::string& camera,
                      float orbit_yaw, float orbit_pitch, bool wireframe, int samples,
                      const py::object& pinhole) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  options.shading = ShadingFromString(shading);
  options.camera = CameraPresetFromString(camera);
  options.orbit_yaw = orbit_yaw;
  options.orbit_pitch = orbit_pitch;
  options.wireframe = wireframe;
  options.samples = samples;
  if (!pinhole.is_none()) options.pinhole = pinhole.cast<Camera>();
  options.Check();
  return options;
}

// The mesh to draw: `mesh`, or a copy with `vertices` (V, 3) in place of its positions.
std::optional<Mesh> Posed(const Mesh& mesh, const py::object& vertices) {
  if (vertices.is_none()) return std::nullopt;
  Mesh posed = mesh;
  posed.positions = ToPositions(vertices, "vertices");
  if (posed.positions.rows() != mesh.positions.rows()) {
    throw Error("vertices: expected " + std::to_string(mesh.NumVertices()) + " rows, got " +
                std::to_string(posed.positions.rows()));
  }
  return posed;
}

}  // namespace

void BindRender(py::module_& m) {
  py::class_<PyRenderer>(
      m, "Renderer",
      "The offscreen renderer: OpenGL 3.3 core through EGL on a GPU, or facies' CPU rasterizer "
      "(the same picture). It keeps the last topology; calls are serialised. Use it from the "
      "thread that made it.")
      .def(py::init([](const std::string& backend, int threads) {
             const RenderBackend kind = RenderBackendFromString(backend);
             py::gil_scoped_release release;
             return std::make_unique<PyRenderer>(kind, threads);
           }),
           py::arg("backend") = "auto", py::arg("threads") = 0,
           "backend: 'auto' (a hardware GPU through EGL when there is one, else the CPU "
           "rasterizer), 'gl' (OpenGL whatever the driver, llvmpipe without a GPU) or 'cpu'. "
           "threads: the CPU rasterizer's (0: up to 2). Raises facies.Error for 'gl' when there is "
           "no EGL display or OpenGL 3.3 context.")
      .def_property_readonly(
          "backend",
          [](const PyRenderer& r) { return std::string(ToString(r.renderer.backend())); },
          "'gl' or 'cpu': the backend drawing.")
      .def_property_readonly(
          "description", [](const PyRenderer& r) { return r.renderer.Description(); },
          "'OpenGL 4.5 (Core Profile) Mesa ..., llvmpipe (...)', 'facies CPU rasterizer (AVX2, 2 "
          "threads)'.")
      .def(
          "render",
          [](PyRenderer& r, const Mesh& mesh, const py::object& vertices, int width, int height,
             const std::string& shading, const std::string& camera, float orbit_yaw,
             float orbit_pitch, bool wireframe, int samples, const py::object& pinhole) {
            const RenderOptions options = Options(width, height, shading, camera, orbit_yaw,
                                                  orbit_pitch, wireframe, samples, pinhole);
            const std::optional<Mesh> posed = Posed(mesh, vertices);
            Image image;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(r.mutex);
              image = r.renderer.Render(posed ? *posed : mesh, options);
            }
            return ImageToArray(std::move(image));
          },
          py::arg("mesh"), py::arg("vertices") = py::none(), py::arg("width") = 512,
          py::arg("height") = 512, py::arg("shading") = "phong", py::arg("camera") = "portrait",
          py::arg("orbit_yaw") = 0.0f, py::arg("orbit_pitch") = 0.0f, py::arg("wireframe") = false,
          py::arg("samples") = 4, py::arg("pinhole") = py::none(),
          R"(The mesh drawn into an (H, W, 3) uint8 RGB array (row 0 at the top; it owns the
renderer's pixels: no copy).

vertices: (V, 3) positions to draw instead of the mesh's (a Rig.deform result).
shading: 'flat', 'gouraud' or 'phong'. camera: 'front', 'three-quarter-left', ...,
'profile-left', 'mouth', 'face', 'portrait'; orbit_yaw / orbit_pitch in degrees. pinhole: a
calibrated Camera (pixels of width x height) instead. Sizes 16..3840 x 16..2160, samples 1..16.
Releases the GIL.)")
      .def(
          "render_poses",
          [](PyRenderer& r, const Rig& rig, const std::string& catalog,
             const std::vector<std::string>& names, int width, int height, int columns,
             const std::string& camera, const py::object& progress) {
            PoseCatalog kind = PoseCatalog::kActionUnits;
            if (catalog == "emotions")
              kind = PoseCatalog::kEmotions;
            else if (catalog == "arkit")
              kind = PoseCatalog::kArkit;
            else if (catalog == "visemes")
              kind = PoseCatalog::kVisemes;
            else if (catalog == "params")
              kind = PoseCatalog::kParams;
            else if (catalog != "action_units")
              throw Error("catalog '" + catalog + "': unknown");
            SheetOptions options;
            options.render = Options(width, height, "phong", camera, 0, 0, false, 4, py::none());
            options.columns = columns;
            options.progress = Callback<int, int>(progress);
            const std::vector<NamedPose> poses = CatalogPoses(rig, kind, names);
            Image sheet;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(r.mutex);
              std::unique_lock<std::mutex> stages = StageLock(rig);
              sheet = RenderPoseSheet(rig, poses, options, &r.renderer);
            }
            return ImageToArray(std::move(sheet));
          },
          py::arg("rig"), py::arg("catalog") = "emotions",
          py::arg("names") = std::vector<std::string>{}, py::arg("width") = 256,
          py::arg("height") = 256, py::arg("columns") = 6, py::arg("camera") = "face",
          py::arg("progress") = py::none(),
          "A labelled contact sheet of a catalogue's poses (Rig.catalog), (H, W, 3) uint8.")
      .def(
          "render_video",
          [](PyRenderer& r, const Animation& animation, const Rig& rig,
             const std::filesystem::path& path, double fps, int width, int height,
             const std::string& camera, const py::object& progress) {
            RenderOptions options =
                Options(width, height, "phong", camera, 0, 0, false, 4, py::none());
            const auto report = Callback<int, int>(progress);
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(r.mutex);
            std::unique_lock<std::mutex> stages = StageLock(rig);
            return RenderAnimationVideo(animation, rig, options,
                                        fps > 0 ? fps : animation.timeline.fps, path, &r.renderer,
                                        report);
          },
          py::arg("animation"), py::arg("rig"), py::arg("path"), py::arg("fps") = 0.0,
          py::arg("width") = 512, py::arg("height") = 512, py::arg("camera") = "portrait",
          py::arg("progress") = py::none(),
          "Renders the animation into an MP4 (H.264, with its sound; ffmpeg). Returns the frame "
          "count; progress(done, frames).");

  m.def(
      "frame_camera",
      [](const Mesh& mesh, int width, int height, const std::string& camera, float orbit_yaw,
         float orbit_pitch) {
        return FrameCamera(mesh, Options(width, height, "phong", camera, orbit_yaw, orbit_pitch,
                                         false, 4, py::none()));
      },
      py::arg("mesh"), py::arg("width") = 512, py::arg("height") = 512,
      py::arg("camera") = "portrait", py::arg("orbit_yaw") = 0.0f, py::arg("orbit_pitch") = 0.0f,
      "The Camera a render call draws through: project() gives the pixel where a point is "
      "drawn.");
}

}  // namespace facies::python
