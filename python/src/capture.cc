// capture: camera calibration (DLT + Ceres), triangulation, bundle adjustment, capture projects
// and the personal head from photos (ReconstructHead).
#include <pybind11/eigen.h>

#include <filesystem>

#include "common.h"
#include "facies/capture/bundle_adjustment.h"
#include "facies/capture/calibration.h"
#include "facies/capture/capture_project.h"
#include "facies/capture/point_triangulation.h"
#include "facies/capture/reconstruct_head.h"
#include "python_types.h"

namespace facies::python {

namespace {

using PointsNx3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using PixelsNx2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

TriangulationMethod MethodFromString(const std::string& name) {
  if (name == "svd") return TriangulationMethod::kSvd;
  if (name == "normal_equations") return TriangulationMethod::kNormalEquations;
  throw Error("method '" + name + "': expected svd or normal_equations");
}

py::dict CalibrationDict(const CalibrationSummary& s) {
  py::dict d;
  d["dlt_rms"] = s.dlt_rms;
  d["final_rms"] = s.final_rms;
  d["residuals"] = s.residuals;
  d["iterations"] = s.iterations;
  d["seconds"] = s.seconds;
  d["brief_report"] = s.BriefReport();
  return d;
}

}  // namespace

void BindCapture(py::module_& m) {
  m.def(
      "calibrate_camera",
      [](const PointsNx3& points, const PixelsNx2& pixels, bool refine, bool distortion,
         bool zero_skew, int max_iterations) {
        if (points.rows() != pixels.rows()) {
          throw Error("calibrate_camera: got " + std::to_string(points.rows()) + " points and " +
                      std::to_string(pixels.rows()) + " pixels");
        }
        std::vector<Correspondence> correspondences(points.rows());
        for (Eigen::Index i = 0; i < points.rows(); ++i) {
          correspondences[i].x_in_world = points.row(i).transpose();
          correspondences[i].pixel = pixels.row(i).transpose();
        }
        CalibrationOptions options;
        options.refine = refine;
        options.distortion = distortion;
        options.zero_skew = zero_skew;
        options.max_iterations = max_iterations;
        CalibrationSummary summary;
        Camera camera;
        {
          py::gil_scoped_release release;
          camera = Calibrate(correspondences, options, &summary);
        }
        return std::make_pair(camera, CalibrationDict(summary));
      },
      py::arg("points"), py::arg("pixels"), py::arg("refine") = true, py::arg("distortion") = false,
      py::arg("zero_skew") = true, py::arg("max_iterations") = 100,
      R"(A camera from reference points: (N, 3) world points and (N, 2) pixels where they were
measured (N >= 6, not all on a plane) -> (Camera, summary dict with dlt_rms, final_rms in
pixels). The DLT with Hartley's normalisation (Hartley and Zisserman 7.1), then the
reprojection error minimised (Ceres), optionally with radial distortion k1, k2.)");

  m.def(
      "triangulate_point",
      [](const std::vector<Camera>& cameras, const std::vector<int>& views, const PixelsNx2& pixels,
         const std::string& method, bool refine, bool ransac, double inlier_px, uint64_t seed) {
        if (views.size() != static_cast<size_t>(pixels.rows())) {
          throw Error("triangulate_point: got " + std::to_string(views.size()) + " views and " +
                      std::to_string(pixels.rows()) + " pixels");
        }
        std::vector<Observation> observations(views.size());
        for (size_t i = 0; i < views.size(); ++i) {
          observations[i] = {views[i], pixels.row(i).transpose()};
        }
        TriangulationOptions options;
        options.method = MethodFromString(method);
        options.refine = refine;
        options.ransac = ransac;
        options.inlier_px = inlier_px;
        options.seed = seed;
        options.Check();
        const TriangulatedPoint p = TriangulatePoint(cameras, observations, options);
        py::dict d;
        d["point"] = p.x_in_world;
        d["residuals"] = p.residuals;
        d["rms"] = p.RmsResidual();
        d["angle_deg"] = p.angle_deg;
        d["behind"] = p.behind;
        d["small_angle"] = p.small_angle;
        d["inliers"] = p.inliers;
        return d;
      },
      py::arg("cameras"), py::arg("views"), py::arg("pixels"), py::arg("method") = "svd",
      py::arg("refine") = true, py::arg("ransac") = false, py::arg("inlier_px") = 4.0,
      py::arg("seed") = 1,
      "One point seen in several photos: views[i] indexes `cameras`, pixels (n, 2) -> {'point': "
      "(3,), 'residuals' (px), 'rms', 'angle_deg', 'behind', 'small_angle', 'inliers'} "
      "(Hartley and Zisserman 12.2; nonlinear refinement, RANSAC over the views).");

  m.def(
      "triangulate",
      [](const std::vector<Camera>& cameras,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& pixels,
         const std::string& method) {
        if (pixels.ndim() != 3 || pixels.shape(1) != static_cast<py::ssize_t>(cameras.size()) ||
            pixels.shape(2) != 2) {
          throw Error("pixels: expected an (N, " + std::to_string(cameras.size()) +
                      ", 2) array: each point's pixel in each camera");
        }
        if (cameras.size() < 2) throw Error("triangulate: expected two cameras or more");
        std::vector<Matrix34d> projections;
        for (const Camera& c : cameras) projections.push_back(c.Projection());
        const size_t n = pixels.shape(0);
        std::vector<Eigen::Vector3d> points(n);
        const TriangulationMethod mode = MethodFromString(method);
        {
          py::gil_scoped_release release;
          TriangulateLinear(projections, pixels.data(), n, mode, points.data());
        }
        PointsNx3 out(n, 3);
        for (size_t i = 0; i < n; ++i) out.row(i) = points[i].transpose();
        return out;
      },
      py::arg("cameras"), py::arg("pixels"), py::arg("method") = "svd",
      "The fast path for many points seen by the same cameras: (N, C, 2) pixels -> (N, 3) "
      "points, linear triangulation only (no distortion, refinement or RANSAC).");

  m.def(
      "bundle_adjust",
      [](std::vector<Camera> cameras, PointsNx3 points, const std::vector<int>& observed_camera,
         const std::vector<int>& observed_point, const PixelsNx2& pixels,
         const std::vector<int>& fixed_points, bool refine_intrinsics, int max_iterations) {
        if (observed_camera.size() != observed_point.size() ||
            observed_camera.size() != static_cast<size_t>(pixels.rows())) {
          throw Error("bundle_adjust: observations need a camera, a point and a pixel each");
        }
        std::vector<PointObservation> observations(observed_camera.size());
        for (size_t i = 0; i < observations.size(); ++i) {
          observations[i] = {observed_camera[i], observed_point[i], pixels.row(i).transpose()};
        }
        std::vector<Eigen::Vector3d> xs(points.rows());
        for (Eigen::Index i = 0; i < points.rows(); ++i) xs[i] = points.row(i).transpose();
        BundleOptions options;
        options.fixed_points = fixed_points;
        options.refine_intrinsics = refine_intrinsics;
        options.max_iterations = max_iterations;
        BundleSummary summary;
        {
          py::gil_scoped_release release;
          summary = BundleAdjust(observations, &cameras, &xs, options);
        }
        for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) = xs[i].transpose();
        py::dict d;
        d["initial_rms"] = summary.initial_rms;
        d["final_rms"] = summary.final_rms;
        d["iterations"] = summary.iterations;
        return py::make_tuple(cameras, points, d);
      },
      py::arg("cameras"), py::arg("points"), py::arg("observed_camera"), py::arg("observed_point"),
      py::arg("pixels"), py::arg("fixed_points") = std::vector<int>{},
      py::arg("refine_intrinsics") = false, py::arg("max_iterations") = 200,
      "Cameras and (N, 3) points refined together (Triggs et al. 2000; Ceres, Schur "
      "complement): observation i is point observed_point[i] at pixels[i] in camera "
      "observed_camera[i]. Returns (cameras, points, summary).");

  py::class_<CaptureProject>(m, "CaptureProject",
                             "Photos, reference points with known 3D positions and what was "
                             "measured in each photo (docs/formats.md, 'Capture projects').")
      .def_static("read", &ReadCaptureProject, py::arg("path"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source, const std::string& folder) {
            return ParseCaptureProject(text, source, folder);
          },
          py::arg("text"), py::arg("source") = "capture.json", py::arg("folder") = "")
      .def_property_readonly("photo_names",
                             [](const CaptureProject& p) {
                               std::vector<std::string> names;
                               for (const CapturePhoto& photo : p.photos)
                                 names.push_back(photo.name);
                               return names;
                             })
      .def_readonly("reference_points", &CaptureProject::reference_points,
                    "{name: (3,) position}.");

  m.def(
      "solve_capture",
      [](const CaptureProject& project) {
        CaptureSolution solution;
        {
          py::gil_scoped_release release;
          solution = SolveCapture(project);
        }
        py::dict points;
        for (const auto& [name, p] : solution.points) points[py::str(name)] = p.x_in_world;
        py::dict d;
        d["cameras"] = solution.cameras;
        d["points"] = points;
        d["bundle_adjusted"] = solution.bundle_adjusted;
        d["bundle_final_rms"] = solution.bundle.final_rms;
        d["warnings"] = solution.warnings;
        return d;
      },
      py::arg("project"),
      "Calibrates every photo, triangulates the other named points and bundle-adjusts: "
      "{'cameras': [Camera], 'points': {name: (3,)}, 'bundle_adjusted', 'bundle_final_rms', "
      "'warnings'}.");

  m.def(
      "reconstruct_head",
      [](const CaptureProject& project, const std::string& texture_file, int texture_size,
         double regularization) {
        ReconstructOptions options;
        options.texture_file = texture_file;
        options.texture.size = texture_size;
        options.fit.regularization = regularization;
        PersonalHead head;
        {
          py::gil_scoped_release release;
          head = ReconstructHead(project, options);
        }
        py::dict summary;
        summary["landmarks"] = head.summary.landmarks;
        summary["fit"] = head.summary.fit.BriefReport();
        summary["textured_photos"] = head.summary.textured_photos;
        summary["face_scale"] = head.summary.face_scale;
        summary["warnings"] = head.summary.warnings;
        py::object texture = head.texture.rgb.empty()
                                 ? py::object(py::none())
                                 : py::object(ImageToArray(std::move(head.texture)));
        return py::make_tuple(std::move(head.mesh), texture, summary);
      },
      py::arg("project"), py::arg("texture_file") = "", py::arg("texture_size") = 1024,
      py::arg("regularization") = 0.003,
      R"(A personal, rigged, textured head from a capture project (the whole of `facies
reconstruct`): cameras calibrated, points triangulated, the morphable head fitted to the
triangulated landmarks, the skin's texture baked from photos with images. Returns (Mesh,
texture (S, S, 3) uint8 or None, summary dict). texture_file: what the skin's materials name as
their texture (needed when a photo has an image). Nothing is written.)");
}

}  // namespace facies::python
