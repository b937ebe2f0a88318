// mocap: performance capture. Marker takes (C3D, TRC, CSV) and a face tracker's landmark takes
// as arrays, marker sets, tracking cameras, synthetic takes, and SolveMarkerTake /
// SolveLandmarkTake into a timeline of the rig's parameters.
#include <pybind11/eigen.h>

#include <cstring>
#include <filesystem>
#include <mutex>

#include "common.h"
#include "facies/mocap/landmark_take.h"
#include "facies/mocap/marker_io.h"
#include "facies/mocap/marker_set.h"
#include "facies/mocap/marker_take.h"
#include "facies/mocap/synthetic_take.h"
#include "facies/mocap/take_solve.h"
#include "facies/mocap/tracking_camera.h"
#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"
#include "python_types.h"

namespace facies::python {

namespace {

static_assert(sizeof(Vec3f) == 3 * sizeof(float) && sizeof(Vec2f) == 2 * sizeof(float),
              "takes' points are viewed as packed float arrays");

TakeSolveOptions SolveOptions(double filter_hz, double smoothness, double sparsity, int iterations,
                              int neutral_frame, bool identity, bool head_tracks,
                              double lip_contact_mm, const py::object& progress) {
  TakeSolveOptions options;
  options.filter_hz = filter_hz;
  options.solve.smoothness = smoothness;
  options.solve.sparsity = sparsity;
  options.solve.iterations = iterations;
  options.solve.Check();
  options.actor.neutral_frame = neutral_frame;
  options.actor.identity = identity;
  options.head_tracks = head_tracks;
  options.lip_contact_mm = lip_contact_mm;
  options.progress = Callback<int, int>(progress);
  return options;
}

// An (F, M, 3) or (F, 68, 2) float array's data, checked.
py::array_t<float, py::array::c_style | py::array::forcecast> Points(const py::object& object,
                                                                     py::ssize_t width,
                                                                     py::ssize_t columns,
                                                                     const char* what) {
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array || array.ndim() != 3 || array.shape(2) != columns ||
      (width >= 0 && array.shape(1) != width)) {
    throw Error(std::string(what) + ": expected an (F, " +
                (width >= 0 ? std::to_string(width) : std::string("M")) + ", " +
                std::to_string(columns) + ") float array");
  }
  return array;
}

}  // namespace

void BindMocap(py::module_& m) {
  py::class_<MarkerTake>(m, "MarkerTake",
                         "3D marker trajectories at a fixed rate (C3D, TRC, CSV); missing "
                         "samples are NaN in all three coordinates.")
      .def(py::init([](const std::vector<std::string>& labels, const py::object& positions,
                       double rate, double meters_per_unit) {
             auto array =
                 Points(positions, static_cast<py::ssize_t>(labels.size()), 3, "positions");
             MarkerTake take;
             take.labels = labels;
             take.rate = rate;
             take.meters_per_unit = meters_per_unit;
             take.positions.resize(array.shape(0) * array.shape(1));
             if (array.size() > 0) {
               std::memcpy(static_cast<void*>(take.positions.data()), array.data(),
                           array.size() * sizeof(float));
             }
             take.residuals.assign(take.positions.size(), 0.0f);
             for (size_t i = 0; i < take.positions.size(); ++i) {
               if (!take.positions[i].allFinite()) take.residuals[i] = -1.0f;
             }
             take.Validate("facies.MarkerTake");
             return take;
           }),
           py::arg("labels"), py::arg("positions"), py::arg("rate"),
           py::arg("meters_per_unit") = 0.001,
           "A take from M labels and (F, M, 3) positions (NaN: missing) at `rate` frames per "
           "second; meters_per_unit 0.001 for millimetres.")
      .def_readwrite("rate", &MarkerTake::rate, "Frames per second.")
      .def_readwrite("meters_per_unit", &MarkerTake::meters_per_unit,
                     "Of the positions: 0.001 for mm; 0 when unknown.")
      .def_readonly("labels", &MarkerTake::labels, "One per marker, unique.")
      .def_property_readonly("num_frames", &MarkerTake::NumFrames)
      .def_property_readonly("num_markers", &MarkerTake::NumMarkers)
      .def_property_readonly(
          "positions",
          [](py::object self) {
            MarkerTake& take = self.cast<MarkerTake&>();
            return View<float>(take.positions.empty() ? nullptr : take.positions[0].data(),
                               {take.NumFrames(), take.NumMarkers(), 3}, self, true);
          },
          "(F, M, 3) float32, a writeable view (no copy); NaN where a marker was lost.")
      .def_property_readonly(
          "residuals",
          [](py::object self) {
            MarkerTake& take = self.cast<MarkerTake&>();
            return View<float>(take.residuals.data(), {take.NumFrames(), take.NumMarkers()}, self,
                               true);
          },
          "(F, M) float32 view: each sample's residual (negative where missing).")
      .def_property_readonly(
          "events",
          [](const MarkerTake& take) {
            std::vector<std::tuple<std::string, std::string, double>> events;
            for (const MarkerEvent& e : take.events)
              events.emplace_back(e.label, e.context, e.time);
            return events;
          },
          "[(label, context, time s)].")
      .def(
          "validate", [](const MarkerTake& t, const std::string& where) { t.Validate(where); },
          py::arg("where") = "take")
      .def("__repr__", [](const MarkerTake& t) {
        return "<facies.MarkerTake: " + std::to_string(t.NumMarkers()) + " markers, " +
               std::to_string(t.NumFrames()) + " frames at " + std::to_string(t.rate) + " Hz>";
      });
  m.def(
      "read_marker_take",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return ReadMarkerTake(path);
      },
      py::arg("path"),
      "A marker take by extension: .c3d (all three processor formats), .trc, .csv.");
  m.def("write_marker_take", &WriteMarkerTake, py::arg("take"), py::arg("path"),
        "Writes .c3d, .trc or .csv by extension, atomically.");

  py::class_<LandmarkTake>(m, "LandmarkTake",
                           "A face tracker's 68 2D landmarks per video frame (OpenFace 2.0 CSV, "
                           "plain CSV / JSON); NaN where the face was lost.")
      .def(py::init([](const py::object& times, const py::object& points, double rate) {
             const std::vector<float> t = ToFloats(times, "times");
             auto array = Points(points, kTrackedLandmarks, 2, "points");
             if (static_cast<size_t>(array.shape(0)) != t.size()) {
               throw Error("points: expected one frame per time");
             }
             LandmarkTake take;
             take.rate = rate;
             take.times.assign(t.begin(), t.end());
             take.points.resize(array.shape(0) * kTrackedLandmarks);
             if (array.size() > 0) {
               std::memcpy(static_cast<void*>(take.points.data()), array.data(),
                           array.size() * sizeof(float));
             }
             take.confidence.assign(t.size(), 1.0f);
             take.Validate("facies.LandmarkTake");
             return take;
           }),
           py::arg("times"), py::arg("points"), py::arg("rate"),
           "A take from (F,) times (s) and (F, 68, 2) pixels (x right, y down).")
      .def_readwrite("rate", &LandmarkTake::rate)
      .def_property_readonly("num_frames", &LandmarkTake::NumFrames)
      .def_property_readonly(
          "times",
          [](py::object self) {
            LandmarkTake& take = self.cast<LandmarkTake&>();
            return View<double>(take.times.data(), {take.NumFrames()}, self, false);
          },
          "(F,) float64 seconds from the first frame (read-only view).")
      .def_property_readonly(
          "points",
          [](py::object self) {
            LandmarkTake& take = self.cast<LandmarkTake&>();
            return View<float>(take.points.empty() ? nullptr : take.points[0].data(),
                               {take.NumFrames(), kTrackedLandmarks, 2}, self, true);
          },
          "(F, 68, 2) float32 pixels, a writeable view (no copy).")
      .def_property_readonly(
          "confidence",
          [](py::object self) {
            LandmarkTake& take = self.cast<LandmarkTake&>();
            return View<float>(take.confidence.data(),
                               {static_cast<py::ssize_t>(take.confidence.size())}, self, true);
          },
          "(F,) float32 0..1.");
  m.def(
      "read_landmark_take",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return ReadLandmarkTake(path);
      },
      py::arg("path"), "A landmark take: .csv (OpenFace 2.0 or plain) or .json.");

  py::class_<MarkerSet>(m, "MarkerSet",
                        "Where each marker sits on the head (a landmark, a vertex, a face "
                        "point, or rigid to the skull).")
      .def_property_readonly("names",
                             [](const MarkerSet& s) {
                               std::vector<std::string> names;
                               for (const MarkerPlacement& p : s.markers) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly("rigid", [](const MarkerSet& s) {
        std::vector<std::string> names;
        for (const MarkerPlacement& p : s.markers) {
          if (p.rigid) names.push_back(p.name);
        }
        return names;
      });
  m.def("default_marker_set", &DefaultMarkerSet, py::arg("mesh"),
        "The default 30-marker facial layout (data/mocap/face30.json) on the built-in head's "
        "topology.");
  m.def("read_marker_set", &ReadMarkerSet, py::arg("path"), py::arg("mesh"),
        "A marker-set JSON resolved on `mesh`.");

  py::class_<TrackingCamera>(m, "TrackingCamera",
                             "The camera a tracker's video was filmed with (pose identity).")
      .def(py::init([](const Camera& camera, int width, int height) {
             return TrackingCamera{camera, width, height};
           }),
           py::arg("camera"), py::arg("width") = 0, py::arg("height") = 0)
      .def_readwrite("camera", &TrackingCamera::camera)
      .def_readwrite("width", &TrackingCamera::width)
      .def_readwrite("height", &TrackingCamera::height);
  m.def("default_tracking_camera", &DefaultTrackingCamera, py::arg("width"), py::arg("height"),
        py::arg("horizontal_fov_deg") = 50.0,
        "A pinhole for a video of that size (pixels) with that horizontal field of view.");
  m.def("read_tracking_camera", &ReadTrackingCamera, py::arg("path"));

  py::class_<TakeSolution>(m, "TakeSolution",
                           "A solved take: an animation of the rig's parameters at the take's "
                           "rate, and a report per frame.")
      .def_readonly("animation", &TakeSolution::animation)
      .def_property_readonly(
          "timeline", [](const TakeSolution& s) { return s.animation.timeline; }, "(a copy)")
      .def_property_readonly(
          "actor_rig",
          [](const TakeSolution& s) { return std::const_pointer_cast<Rig>(s.actor_rig); },
          "The rig on the actor's head (3D with calibration), or None.")
      .def_readonly("seconds", &TakeSolution::seconds)
      .def_property_readonly(
          "times",
          [](const TakeSolution& s) {
            std::vector<double> t;
            for (const TakeFrame& f : s.frames) t.push_back(f.time);
            const py::ssize_t n = static_cast<py::ssize_t>(t.size());
            return Own<double>(std::move(t), {n});
          },
          "(F,) float64 frame times, s.")
      .def_property_readonly(
          "rms",
          [](const TakeSolution& s) {
            std::vector<double> r;
            for (const TakeFrame& f : s.frames) r.push_back(f.fit.rms);
            const py::ssize_t n = static_cast<py::ssize_t>(r.size());
            return Own<double>(std::move(r), {n});
          },
          "(F,) float64 RMS of each frame's fit: mm (markers) or pixels (landmarks).")
      .def_property_readonly(
          "head_angles_deg",
          [](const TakeSolution& s) {
            std::vector<double> a;
            for (const TakeFrame& f : s.frames) {
              a.insert(a.end(), f.head_angles_deg.data(), f.head_angles_deg.data() + 3);
            }
            return Own<double>(std::move(a), {static_cast<py::ssize_t>(s.frames.size()), 3});
          },
          "(F, 3) float64 yaw, pitch, roll from the neutral frame, degrees.")
      .def_property_readonly(
          "worst",
          [](const TakeSolution& s) {
            std::vector<std::string> w;
            for (const TakeFrame& f : s.frames) w.push_back(f.worst);
            return w;
          },
          "Per frame, the marker or landmark with the largest residual.")
      .def("summary", &TakeSolution::Summary, "Medians and worst frames, in a few lines.")
      .def("frame_table", &TakeSolution::FrameTable, "One line per frame.");

  m.def(
      "solve_marker_take",
      [](const MarkerTake& take, const Rig& rig, const py::object& marker_set,
         const py::object& model, double filter_hz, double smoothness, double sparsity,
         int iterations, int neutral_frame, bool identity, bool head_tracks, double lip_contact_mm,
         const py::object& progress) {
        const MarkerSet set =
            marker_set.is_none() ? DefaultMarkerSet(rig.rest()) : marker_set.cast<MarkerSet>();
        std::shared_ptr<MorphableHead> head =
            model.is_none() ? nullptr : model.cast<std::shared_ptr<MorphableHead>>();
        const TakeSolveOptions options =
            SolveOptions(filter_hz, smoothness, sparsity, iterations, neutral_frame, identity,
                         head_tracks, lip_contact_mm, progress);
        py::gil_scoped_release release;
        return SolveMarkerTake(take, rig, set, options, head.get());
      },
      py::arg("take"), py::arg("rig"), py::arg("marker_set") = py::none(),
      py::arg("model") = py::none(), py::arg("filter_hz") = -1.0, py::arg("smoothness") = 0.5,
      py::arg("sparsity") = 1.0, py::arg("iterations") = 6, py::arg("neutral_frame") = 0,
      py::arg("identity") = true, py::arg("head_tracks") = true, py::arg("lip_contact_mm") = 0.5,
      py::arg("progress") = py::none(),
      R"(A marker take -> TakeSolution: the rig's parameters per frame (projected Gauss-Newton
on the rig restricted to the measured vertices, warm-started, with smoothness and sparsity
priors in face-motion units), the head's turn as head_yaw/pitch/roll tracks.

marker_set: default_marker_set(rig.rest) unless given. model: a MorphableHead to fit the
actor's identity at the neutral frame (-1: none). filter_hz: low-pass cutoff (negative: 10 Hz;
0: none). progress(done, frames). Releases the GIL.)");
  m.def(
      "solve_landmark_take",
      [](const LandmarkTake& take, const Rig& rig, const TrackingCamera& camera, double filter_hz,
         double smoothness, double sparsity, int iterations, int neutral_frame, bool head_tracks,
         double lip_contact_mm, const py::object& progress) {
        const TakeSolveOptions options =
            SolveOptions(filter_hz, smoothness, sparsity, iterations, neutral_frame, true,
                         head_tracks, lip_contact_mm, progress);
        py::gil_scoped_release release;
        return SolveLandmarkTake(take, rig, camera, options);
      },
      py::arg("take"), py::arg("rig"), py::arg("camera"), py::arg("filter_hz") = -1.0,
      py::arg("smoothness") = 0.5, py::arg("sparsity") = 1.0, py::arg("iterations") = 6,
      py::arg("neutral_frame") = 0, py::arg("head_tracks") = true, py::arg("lip_contact_mm") = 0.5,
      py::arg("progress") = py::none(),
      "A tracker's landmark take seen by `camera` -> TakeSolution (the head's pose solved "
      "with the parameters; residuals in pixels; filter_hz negative: 6 Hz).");

  m.def(
      "sample_marker_take",
      [](const Animation& animation, const Rig& rig, const py::object& marker_set, double rate,
         double noise_mm, double dropout, double head_turn_deg, double head_sway_mm,
         uint64_t seed) {
        const MarkerSet set =
            marker_set.is_none() ? DefaultMarkerSet(rig.rest()) : marker_set.cast<MarkerSet>();
        SyntheticTakeOptions options;
        options.rate = rate;
        options.noise = noise_mm;
        options.dropout = dropout;
        options.head_turn_deg = head_turn_deg;
        options.head_sway_mm = head_sway_mm;
        options.seed = seed;
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> stages = StageLock(rig);
        return SampleMarkerTake(animation, rig, set, options);
      },
      py::arg("animation"), py::arg("rig"), py::arg("marker_set") = py::none(),
      py::arg("rate") = 120.0, py::arg("noise_mm") = 0.5, py::arg("dropout") = 0.0,
      py::arg("head_turn_deg") = 0.0, py::arg("head_sway_mm") = 0.0, py::arg("seed") = 1,
      "A synthetic marker take (mm) of an animation on a rig, as a capture system would record "
      "it: noise, lost samples, head motion; seeded.");
  m.def(
      "sample_landmark_take",
      [](const Animation& animation, const Rig& rig, const TrackingCamera& camera, double distance,
         double rate, double noise_px, uint64_t seed) {
        SyntheticTakeOptions options;
        options.rate = rate;
        options.noise = noise_px;
        options.seed = seed;
        py::gil_scoped_release release;
        std::unique_lock<std::mutex> stages = StageLock(rig);
        return SampleLandmarkTake(animation, rig, camera, distance, options);
      },
      py::arg("animation"), py::arg("rig"), py::arg("camera"), py::arg("distance"),
      py::arg("rate") = 30.0, py::arg("noise_px") = 0.5, py::arg("seed") = 1,
      "The rig's 68 landmarks over an animation as `camera` sees them, the head `distance` "
      "(mesh units) in front of it.");
}

}  // namespace facies::python
