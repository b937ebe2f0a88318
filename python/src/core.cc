// core: Mesh, Audio, Camera, images, the thread pool, mesh files, the built-in head's folder.
#include <pybind11/eigen.h>

#include <cstring>
#include <filesystem>
#include <mutex>

#include "common.h"
#include "facies/core/audio.h"
#include "facies/core/camera.h"
#include "facies/core/data_dir.h"
#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"
#include "facies/core/mesh.h"
#include "facies/core/normals.h"
#include "facies/core/roles.h"
#include "facies/core/thread_pool.h"
#include "facies/core/triangulation.h"
#include "python_types.h"

namespace facies::python {

Positions ToPositions(const py::handle& object, const char* what) {
  py::array_t<float, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 2 || array.shape(1) != 3) {
    throw Error(std::string(what) + ": expected an (n, 3) array of floats");
  }
  Positions positions(array.shape(0), 3);
  if (array.size() > 0) std::memcpy(positions.data(), array.data(), array.size() * sizeof(float));
  return positions;
}

std::vector<float> ToFloats(const py::handle& object, const char* what) {
  py::array_t<float, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 1) throw Error(std::string(what) + ": expected a 1-D array");
  return std::vector<float>(array.data(), array.data() + array.size());
}

namespace {

std::vector<int32_t> ToInts(const py::handle& object, const char* what) {
  py::array_t<int32_t, py::array::c_style | py::array::forcecast> array;
  try {
    array = py::array_t<int32_t, py::array::c_style | py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 1) throw Error(std::string(what) + ": expected a 1-D int array");
  return std::vector<int32_t>(array.data(), array.data() + array.size());
}

// Faces from an (F, k) int array or a sequence of index sequences.
void SetFaces(Mesh* mesh, const py::handle& faces) {
  mesh->face_offsets = {0};
  mesh->corner_vertices.clear();
  if (py::isinstance<py::array>(faces)) {
    auto array = py::array_t<int32_t, py::array::c_style | py::array::forcecast>::ensure(faces);
    if (!array || array.ndim() != 2) throw Error("faces: expected an (F, k) int array");
    const int k = static_cast<int>(array.shape(1));
    for (py::ssize_t f = 0; f < array.shape(0); ++f) {
      mesh->AddFace(std::span<const int32_t>(array.data() + f * k, k));
    }
    return;
  }
  for (const py::handle face : faces) {
    const std::vector<int32_t> corners = ToInts(face, "faces[i]");
    mesh->AddFace(corners);
  }
}

py::object Faces(const Mesh& mesh) {
  const int n = mesh.NumFaces();
  bool uniform = n > 0;
  for (int f = 1; f < n && uniform; ++f) uniform = mesh.FaceSize(f) == mesh.FaceSize(0);
  if (uniform) {
    std::vector<int32_t> corners = mesh.corner_vertices;
    return Own<int32_t>(std::move(corners), {n, mesh.FaceSize(0)});
  }
  py::list faces;
  for (int f = 0; f < n; ++f) {
    const std::span<const int32_t> face = mesh.Face(f);
    faces.append(Own<int32_t>(std::vector<int32_t>(face.begin(), face.end()),
                              {static_cast<py::ssize_t>(face.size())}));
  }
  return faces;
}

const char* SideName(Side side) {
  return side == Side::kLeft ? "left" : side == Side::kRight ? "right" : "";
}

}  // namespace

py::array_t<uint8_t> ImageToArray(Image image) {
  const int height = image.height, width = image.width;
  return Own<uint8_t>(std::move(image.rgb), {height, width, 3});
}

Image ArrayToImage(const py::handle& object) {
  auto array = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array || array.ndim() != 3 || array.shape(2) != 3) {
    throw Error("image: expected an (H, W, 3) uint8 array");
  }
  Image image;
  image.height = static_cast<int>(array.shape(0));
  image.width = static_cast<int>(array.shape(1));
  image.rgb.assign(array.data(), array.data() + array.size());
  return image;
}

Audio ToAudio(const py::handle& samples, int sample_rate) {
  if (py::isinstance<Audio>(samples)) return samples.cast<Audio>();
  if (sample_rate <= 0) throw Error("sample_rate: expected a positive rate in Hz");
  Audio audio;
  audio.samples = ToFloats(samples, "samples");
  audio.sample_rate = sample_rate;
  return audio;
}

void BindCore(py::module_& m) {
  m.def(
      "data_dir", [] { return DataDir().string(); },
      "The data folder (the built-in head, rigs, identity modes): $FACIES_DATA_DIR when set, "
      "else the source tree's data/, else the installed share/facies.");

  py::class_<Material>(m, "Material", "A surface material (OBJ/MTL Phong terms).")
      .def_readwrite("name", &Material::name)
      .def_property(
          "diffuse", [](const Material& x) { return Vec3f(x.diffuse); },
          [](Material& x, const Vec3f& v) { x.diffuse = v; }, "Kd, linear RGB in [0, 1].")
      .def_readwrite("shininess", &Material::shininess, "Ns, the Phong exponent.")
      .def_readwrite("opacity", &Material::opacity, "d: 1 opaque, 0 invisible.")
      .def_readwrite("diffuse_map", &Material::diffuse_map,
                     "A colour texture file, relative to the mesh's folder; '' for none.")
      .def("__repr__", [](const Material& x) { return "<facies.Material '" + x.name + "'>"; });

  py::class_<Part>(m, "Part", "A named region: sorted, unique vertex and face indices.")
      .def_readonly("name", &Part::name)
      .def_property_readonly(
          "vertices",
          [](const Part& p) {
            return Own<int32_t>(std::vector<int32_t>(p.vertices),
                                {static_cast<py::ssize_t>(p.vertices.size())});
          },
          "(n,) int32 vertex indices.")
      .def_property_readonly(
          "faces",
          [](const Part& p) {
            return Own<int32_t>(std::vector<int32_t>(p.faces),
                                {static_cast<py::ssize_t>(p.faces.size())});
          },
          "(n,) int32 face indices.")
      .def_property_readonly(
          "role", [](const Part& p) { return std::string(ToString(p.role)); },
          "What it is (core/roles.h: 'face', 'eyeball', ...).")
      .def_property_readonly(
          "side", [](const Part& p) { return std::string(SideName(p.side)); },
          "'left', 'right' (the subject's own) or ''.")
      .def("__repr__", [](const Part& p) {
        return "<facies.Part '" + p.name + "': " + std::to_string(p.vertices.size()) + " vertices>";
      });

  py::class_<Mesh>(m, "Mesh",
                   "The one mesh type of facies: polygons as authored, UVs, materials, named "
                   "parts and landmarks, morph targets. Geometry is float32 in the mesh's own "
                   "units (the built-in head: centimetres, +y up, +z forward).")
      .def(py::init([](const py::object& vertices, const py::object& faces) {
             Mesh mesh;
             mesh.positions = ToPositions(vertices, "vertices");
             if (!faces.is_none()) SetFaces(&mesh, faces);
             mesh.Validate("facies.Mesh");
             return mesh;
           }),
           py::arg("vertices"), py::arg("faces") = py::none(),
           "A mesh from (V, 3) vertices and faces: an (F, k) int array or a list of index "
           "lists (polygons). Raises facies.Error for an index out of range.")
      .def_property(
          "vertices",
          [](py::object self) {
            Mesh& mesh = self.cast<Mesh&>();
            return View<float>(mesh.positions.data(), {mesh.NumVertices(), 3}, self, true);
          },
          [](Mesh& mesh, const py::object& vertices) {
            Positions positions = ToPositions(vertices, "vertices");
            if (positions.rows() != mesh.positions.rows()) {
              throw Error("vertices: expected " + std::to_string(mesh.NumVertices()) +
                          " rows (the mesh's vertex count), got " +
                          std::to_string(positions.rows()));
            }
            mesh.positions = std::move(positions);
          },
          "(V, 3) float32 positions, a writeable view of the mesh's own memory (no copy). "
          "Assigning copies an array of the same shape in.")
      .def_property(
          "faces", [](const Mesh& mesh) { return Faces(mesh); },
          [](Mesh& mesh, const py::object& faces) {
            Mesh copy = mesh;
            SetFaces(&copy, faces);
            copy.face_materials.clear();
            copy.corner_uvs.clear();
            copy.Validate("faces");
            mesh = std::move(copy);
          },
          "The faces: an (F, k) int32 array when every face has k corners, else a list of "
          "(k_i,) arrays (a copy). Assigning drops face materials and per-corner UVs.")
      .def_property_readonly(
          "face_offsets",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return View<int32_t>(mesh.face_offsets.data(),
                                 {static_cast<py::ssize_t>(mesh.face_offsets.size())}, self, false);
          },
          "(F + 1,) int32, read-only view: face f's corners are "
          "corner_vertices[face_offsets[f]:face_offsets[f + 1]].")
      .def_property_readonly(
          "corner_vertices",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return View<int32_t>(mesh.corner_vertices.data(), {mesh.NumCorners()}, self, false);
          },
          "(C,) int32, read-only view: the vertex of each face corner.")
      .def(
          "triangles",
          [](const Mesh& mesh) {
            TriangulatedMesh t = Triangulate(mesh);
            const py::ssize_t n = t.triangles.rows();
            return Own<int32_t>(std::move(t.triangles), {n, 3});
          },
          "(T, 3) int32: every face split into the fan (c0, ci, ci+1).")
      .def(
          "vertex_normals",
          [](const Mesh& mesh) {
            Positions normals = ComputePolygonVertexNormals(mesh);
            const py::ssize_t n = normals.rows();
            return Own<float>(std::move(normals), {n, 3});
          },
          "(V, 3) float32 area-weighted unit vertex normals of the polygons.")
      .def_property_readonly(
          "uvs",
          [](py::object self) {
            Mesh& mesh = self.cast<Mesh&>();
            return View<float>(mesh.uvs.data(), {mesh.uvs.rows(), 2}, self, true);
          },
          "(T, 2) float32 texture coordinates (u right, v up), a view; per vertex or indexed "
          "by corner_uvs (uv_layout says which).")
      .def_property_readonly(
          "uv_layout",
          [](const Mesh& mesh) {
            const UvLayout layout = mesh.uv_layout();
            return std::string(layout == UvLayout::kNone        ? "none"
                               : layout == UvLayout::kPerVertex ? "per_vertex"
                                                                : "per_corner");
          },
          "'none', 'per_vertex' or 'per_corner'.")
      .def_property_readonly(
          "parts", [](const Mesh& mesh) { return mesh.parts; },
          "The named parts (a copy), in order.")
      .def(
          "part", [](const Mesh& mesh, const std::string& name) { return mesh.GetPart(name); },
          py::arg("name"), "The part of that name; raises facies.Error when there is none.")
      .def_property_readonly(
          "landmarks",
          [](const Mesh& mesh) {
            py::dict landmarks;
            for (const Landmark& l : mesh.landmarks) landmarks[py::str(l.name)] = l.vertex;
            return landmarks;
          },
          "{name: vertex index}, in the mesh's order (the built-in head: 68, Multi-PIE).")
      .def(
          "landmark_positions",
          [](const Mesh& mesh) {
            Positions points(static_cast<int>(mesh.landmarks.size()), 3);
            for (size_t i = 0; i < mesh.landmarks.size(); ++i) {
              points.row(i) = mesh.positions.row(mesh.landmarks[i].vertex);
            }
            const py::ssize_t n = points.rows();
            return Own<float>(std::move(points), {n, 3});
          },
          "(L, 3) float32: each landmark's vertex position, in the order of `landmarks`.")
      .def_readwrite("materials", &Mesh::materials, "The materials (a copy; assign a list).")
      .def_property_readonly(
          "morph_target_names",
          [](const Mesh& mesh) {
            std::vector<std::string> names;
            for (const MorphTarget& t : mesh.morph_targets) names.push_back(t.name);
            return names;
          },
          "Names of the blendshapes.")
      .def(
          "morph_target",
          [](py::object self, const std::string& name) {
            const Mesh& mesh = self.cast<const Mesh&>();
            const MorphTarget* target = mesh.FindMorphTarget(name);
            if (target == nullptr) throw Error("no morph target '" + name + "'");
            return View<float>(target->deltas.data(), {target->deltas.rows(), 3}, self, false);
          },
          py::arg("name"), "(V, 3) float32 offsets of a blendshape (a read-only view).")
      .def_readwrite("meters_per_unit", &Mesh::meters_per_unit,
                     "Size of one mesh unit in metres (0.01: centimetres); 0 when unknown.")
      .def_property_readonly("num_vertices", &Mesh::NumVertices)
      .def_property_readonly("num_faces", &Mesh::NumFaces)
      .def(
          "validate", [](const Mesh& mesh, const std::string& source) { mesh.Validate(source); },
          py::arg("source") = "mesh",
          "Raises facies.Error (prefixed with `source`) when the mesh is not self-consistent.")
      .def(
          "copy", [](const Mesh& mesh) { return Mesh(mesh); }, "A deep copy.")
      .def("__copy__", [](const Mesh& mesh) { return Mesh(mesh); })
      .def("__deepcopy__", [](const Mesh& mesh, const py::object&) { return Mesh(mesh); })
      .def(
          "save",
          [](const Mesh& mesh, const std::filesystem::path& path) { return WriteMesh(mesh, path); },
          py::arg("path"),
          "Writes OBJ, PLY, glTF or GLB by the extension, atomically; returns notes on what the "
          "format could not hold.")
      .def("__repr__", [](const Mesh& mesh) {
        return "<facies.Mesh: " + std::to_string(mesh.NumVertices()) + " vertices, " +
               std::to_string(mesh.NumFaces()) + " faces, " + std::to_string(mesh.parts.size()) +
               " parts, " + std::to_string(mesh.landmarks.size()) + " landmarks>";
      });

  m.def(
      "load_mesh",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return ReadMesh(path);
      },
      py::arg("path"),
      "Reads an OBJ, PLY, glTF or GLB file (by content, else extension). Raises facies.Error "
      "naming the file, line or accessor.");
  m.def(
      "save_mesh",
      [](const Mesh& mesh, const std::filesystem::path& path) { return WriteMesh(mesh, path); },
      py::arg("mesh"), py::arg("path"), "Mesh.save as a function.");

  py::class_<Audio>(m, "Audio", "Mono float32 audio: samples nominally in [-1, 1], a rate in Hz.")
      .def(py::init([](const py::object& samples, int sample_rate) {
             return ToAudio(samples, sample_rate);
           }),
           py::arg("samples"), py::arg("sample_rate"))
      .def_property_readonly(
          "samples",
          [](py::object self) {
            Audio& audio = self.cast<Audio&>();
            return View<float>(audio.samples.data(),
                               {static_cast<py::ssize_t>(audio.samples.size())}, self, true);
          },
          "(N,) float32, a writeable view of the audio's own memory (no copy).")
      .def_readwrite("sample_rate", &Audio::sample_rate, "Hz.")
      .def_property_readonly("duration", &Audio::Duration, "Seconds.")
      .def("__len__", [](const Audio& audio) { return audio.samples.size(); })
      .def("__repr__", [](const Audio& audio) {
        return "<facies.Audio: " + std::to_string(audio.Duration()) + " s at " +
               std::to_string(audio.sample_rate) + " Hz>";
      });

  py::class_<Camera>(m, "Camera",
                     "A projective camera (Hartley and Zisserman ch. 6): intrinsics K, the pose "
                     "camera_from_world = [R | t], radial distortion k1, k2. Pixels: x right, "
                     "y down; the camera looks along +z.")
      .def(py::init([](double fx, double fy, double cx, double cy, double skew,
                       const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                       double k1, double k2) {
             Camera camera;
             camera.intrinsics = {fx, fy, cx, cy, skew};
             camera.rotation = rotation;
             camera.translation = translation;
             camera.distortion = {k1, k2};
             return camera;
           }),
           py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("skew") = 0.0,
           py::arg("rotation") = Eigen::Matrix3d::Identity(),
           py::arg("translation") = Eigen::Vector3d::Zero(), py::arg("k1") = 0.0,
           py::arg("k2") = 0.0)
      .def_property(
          "fx", [](const Camera& c) { return c.intrinsics.fx; },
          [](Camera& c, double v) { c.intrinsics.fx = v; }, "Focal length, pixels.")
      .def_property(
          "fy", [](const Camera& c) { return c.intrinsics.fy; },
          [](Camera& c, double v) { c.intrinsics.fy = v; })
      .def_property(
          "cx", [](const Camera& c) { return c.intrinsics.cx; },
          [](Camera& c, double v) { c.intrinsics.cx = v; }, "Principal point, pixels.")
      .def_property(
          "cy", [](const Camera& c) { return c.intrinsics.cy; },
          [](Camera& c, double v) { c.intrinsics.cy = v; })
      .def_property(
          "skew", [](const Camera& c) { return c.intrinsics.skew; },
          [](Camera& c, double v) { c.intrinsics.skew = v; })
      .def_property(
          "k1", [](const Camera& c) { return c.distortion.k1; },
          [](Camera& c, double v) { c.distortion.k1 = v; })
      .def_property(
          "k2", [](const Camera& c) { return c.distortion.k2; },
          [](Camera& c, double v) { c.distortion.k2 = v; })
      .def_property_readonly(
          "K", [](const Camera& c) { return c.intrinsics.K(); }, "(3, 3) intrinsics.")
      .def_readwrite("rotation", &Camera::rotation, "(3, 3) R of camera_from_world, det +1.")
      .def_readwrite("translation", &Camera::translation, "(3,) t of camera_from_world.")
      .def("projection", &Camera::Projection, "(3, 4) P = K [R | t] (without distortion).")
      .def("centre", &Camera::Centre, "(3,) the centre of projection in the world: -R^T t.")
      .def(
          "project",
          [](const Camera& camera, const Eigen::Matrix<double, Eigen::Dynamic, 3>& points) {
            Eigen::Matrix<double, Eigen::Dynamic, 2> pixels(points.rows(), 2);
            for (Eigen::Index i = 0; i < points.rows(); ++i) {
              pixels.row(i) = camera.Project(points.row(i).transpose()).transpose();
            }
            return pixels;
          },
          py::arg("points"), "(N, 3) world points -> (N, 2) pixels, distortion included.")
      .def_static("from_projection", &Camera::FromProjection, py::arg("P"),
                  "Decomposes a (3, 4) projection (RQ of its left block). Raises facies.Error "
                  "when the block is singular.")
      .def_static(
          "look_at",
          [](double fx, double fy, double cx, double cy, const Eigen::Vector3d& eye,
             const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
            return Camera::LookAt({fx, fy, cx, cy, 0.0}, eye, target, up);
          },
          py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("eye"),
          py::arg("target"), py::arg("up") = Eigen::Vector3d::UnitY(),
          "A camera at `eye` looking at `target`, the world's `up` up in the image.")
      .def("__repr__", [](const Camera& c) {
        return "<facies.Camera fx=" + std::to_string(c.intrinsics.fx) +
               " fy=" + std::to_string(c.intrinsics.fy) + ">";
      });

  m.def(
      "write_png",
      [](const py::object& image, const std::filesystem::path& path) {
        WritePng(ArrayToImage(image), path);
      },
      py::arg("image"), py::arg("path"), "Writes an (H, W, 3) uint8 array as PNG, atomically.");
  m.def(
      "read_image", [](const std::filesystem::path& path) { return ImageToArray(ReadImage(path)); },
      py::arg("path"), "Reads a PNG or JPEG as an (H, W, 3) uint8 array.");

  py::class_<SharedPool, std::shared_ptr<SharedPool>>(
      m, "ThreadPool",
      "Worker threads for Rig.deform(pool=...): vertex ranges deform in parallel (same result). "
      "Calls through one pool are serialised.")
      .def(py::init([](int threads) {
             if (threads < 1 || threads > 256) throw Error("threads: expected 1..256");
             return std::make_shared<SharedPool>(threads);
           }),
           py::arg("threads"), "`threads` in all, the calling one included.")
      .def_property_readonly("size", [](const SharedPool& p) { return p.pool.size(); });
}

}  // namespace facies::python
