#include "facies/render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

#include "egl_context.h"
#include "face_paint.h"
#include "facies/core/bounding_box.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/core/normals.h"
#include "facies/core/triangulation.h"
#include "facies/render/appearance.h"

namespace facies {
namespace {

constexpr float kPi = static_cast<float>(M_PI);

constexpr const char* kShadingNames[] = {"flat", "gouraud", "phong"};
constexpr const char* kCameraNames[] = {"front",
                                        "three-quarter-left",
                                        "three-quarter-right",
                                        "profile-left",
                                        "profile-right",
                                        "mouth",
                                        "face",
                                        "portrait"};

// Also in two builds: with per-vertex lighting (Gouraud) and without, since llvmpipe runs the
// vertex shader on one thread and would light every vertex even where it is not used.
const char* kVertexShader = R"(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 color;
uniform mat4 view;
uniform mat4 projection;
uniform float specular;
uniform float shininess;
out vec3 view_position;
out vec3 view_normal;
out vec3 base_color;
out vec3 gouraud_color;
out float coverage;
vec3 Light(vec3 p, vec3 n, vec3 albedo, float ks, float shine);
void main() {
  vec4 p = view * vec4(position, 1.0);
  view_position = p.xyz;
  view_normal = mat3(view) * normal;
  base_color = pow(color.rgb, vec3(2.2));  // the palette is sRGB; light in linear
  coverage = color.a;
#if SHADING == 1
  gouraud_color = Light(p.xyz, normalize(view_normal), base_color, specular, shininess);
#else
  gouraud_color = vec3(0.0);
#endif
  gl_Position = projection * p;
}
)";

// A soft three-point rig in view space: a key light high on the left, a dim fill on the
// right and a rim light from behind, with a little ambient.
const char* kLighting = R"(
// One light's diffuse and Blinn-Phong specular terms (written out, no arrays or loops:
// llvmpipe keeps straight-line code in registers).
uniform float wrap;
vec3 Lamp(vec3 n, vec3 v, vec3 l, float power, vec3 albedo, float ks, float shine) {
  float diffuse = max((dot(n, l) + wrap) / (1.0 + wrap), 0.0);
  float spec = pow(max(dot(n, normalize(l + v)), 0.0), shine) * step(1e-6, diffuse);
  return power * (diffuse * albedo + ks * spec);
}
vec3 Light(vec3 p, vec3 n, vec3 albedo, float ks, float shine) {
  vec3 v = normalize(-p);
  n *= sign(dot(n, v) + 1e-9);  // light the side the camera sees
  return 0.20 * albedo +
         Lamp(n, v, vec3(-0.4511, 0.5514, 0.7018), 0.85, albedo, ks, shine) +  // key
         Lamp(n, v, vec3(0.7814, 0.1116, 0.6140), 0.30, albedo, ks, shine) +   // fill
         Lamp(n, v, vec3(0.0, 0.5433, -0.8396), 0.40, albedo, ks, shine);     // rim
}
)";

// The fragment shader comes in two builds: with the alpha test (for the sclera's clear cornea
// and the lashes) and without, because a shader that may discard turns off early depth
// testing, which llvmpipe needs to skip hidden fragments.
const char* kFragmentShader = R"(
in vec3 view_position;
in vec3 view_normal;
in vec3 base_color;
in vec3 gouraud_color;
in float coverage;
uniform float specular;
uniform float shininess;
uniform float alpha;
uniform vec3 override_color;
out vec4 fragment;
vec3 Light(vec3 p, vec3 n, vec3 albedo, float ks, float shine);
void main() {
#ifdef ALPHA_TEST
  if (coverage < 0.5) discard;  // the cornea: clear, so the iris behind it shows
#endif
  // One build per shading mode: llvmpipe runs both sides of a branch (masked), even on a
  // uniform, so a runtime switch would pay for every mode on every pixel.
#if defined(OVERRIDE)
  vec3 color = override_color;
#elif SHADING == 0
  vec3 n = normalize(cross(dFdx(view_position), dFdy(view_position)));
  vec3 color = Light(view_position, n, base_color, specular, shininess);
#elif SHADING == 1
  vec3 color = gouraud_color;
#else
  vec3 color = Light(view_position, normalize(view_normal), base_color, specular, shininess);
#endif
  // A gentle tone curve (Reinhard, white at 2.5) and the sRGB gamma.
  color = color * (1.0 + color / 6.25) / (1.0 + color);
  color = pow(clamp(color, 0.0, 1.0), vec3(1.0 / 2.2));
  fragment = vec4(color, alpha);
}
)";

const char* kOverlayVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
uniform mat4 view;
uniform mat4 projection;
out vec3 line_color;
void main() {
  line_color = color;
  gl_Position = projection * view * vec4(position, 1.0);
}
)";
const char* kOverlayFragment = R"(#version 330 core
in vec3 line_color;
out vec4 fragment;
void main() { fragment = vec4(line_color, 1.0); }
)";

const char* kBackgroundVertex = R"(#version 330 core
out float height;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  height = p.y * 0.5 + 0.5;
  gl_Position = vec4(p, 0.999, 1.0);
}
)";
const char* kBackgroundFragment = R"(#version 330 core
in float height;
uniform vec3 top;
uniform vec3 bottom;
out vec4 fragment;
void main() { fragment = vec4(mix(bottom, top, height), 1.0); }
)";

GLuint Compile(GLenum type, std::initializer_list<const char*> sources) {
  const GLuint shader = glCreateShader(type);
  std::vector<const char*> list(sources);
  glShaderSource(shader, static_cast<GLsizei>(list.size()), list.data(), nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw Error(std::string("the renderer's shader does not compile on this OpenGL: ") + log);
  }
  return shader;
}

GLuint Link(std::initializer_list<GLuint> shaders) {
  const GLuint program = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(program, s);
  glLinkProgram(program);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    throw Error(std::string("the renderer's shaders do not link: ") + log);
  }
  for (GLuint s : shaders) glDeleteShader(s);
  return program;
}

// A camera and the depth range the renderer clips it to (mesh units).
struct Framing {
  Camera camera;
  float near = 0.0f, far = 0.0f;
};

// The vision camera (x right, y down, z forward) as OpenGL's view (eye space: y up, z backward)
// and projection: the intrinsics in pixels of a width x height window, whose y counts up from
// the bottom row, so that NDC lands where Camera::Project puts the pixel.
Eigen::Matrix4f GlView(const Camera& camera) {
  Eigen::Matrix4f camera_from_world = Eigen::Matrix4f::Identity();
  camera_from_world.topLeftCorner<3, 3>() = camera.rotation.cast<float>();
  camera_from_world.topRightCorner<3, 1>() = camera.translation.cast<float>();
  return Eigen::Vector4f(1, -1, -1, 1).asDiagonal() * camera_from_world;
}

Eigen::Matrix4f GlProjection(const Framing& framing, int width, int height) {
  const Intrinsics& k = framing.camera.intrinsics;
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  const float near = framing.near, far = framing.far;
  Eigen::Matrix4f projection = Eigen::Matrix4f::Zero();
  projection(0, 0) = 2.0f * static_cast<float>(k.fx) / w;
  projection(0, 1) = -2.0f * static_cast<float>(k.skew) / w;
  projection(0, 2) = 1.0f - 2.0f * static_cast<float>(k.cx) / w;
  projection(1, 1) = 2.0f * static_cast<float>(k.fy) / h;
  projection(1, 2) = 2.0f * static_cast<float>(k.cy) / h - 1.0f;
  projection(2, 2) = -(far + near) / (far - near);
  projection(2, 3) = -2.0f * far * near / (far - near);
  projection(3, 2) = -1.0f;
  return projection;
}

}  // namespace

const char* ToString(Shading shading) { return kShadingNames[static_cast<int>(shading)]; }

Shading ShadingFromString(const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (name == kShadingNames[i]) return static_cast<Shading>(i);
  }
  throw Error("unknown shading '" + Excerpt(name) + "' (expected flat, gouraud or phong)");
}

const char* ToString(CameraPreset camera) { return kCameraNames[static_cast<int>(camera)]; }

CameraPreset CameraPresetFromString(const std::string& name) {
  if (name == "three-quarter") return CameraPreset::kThreeQuarterLeft;
  if (name == "profile") return CameraPreset::kProfileLeft;
  for (int i = 0; i < 8; ++i) {
    if (name == kCameraNames[i]) return static_cast<CameraPreset>(i);
  }
  throw Error(
      "unknown camera '" + Excerpt(name) +
      "' (expected portrait, front, three-quarter[-left|-right], profile[-left|-right], mouth or "
      "face)");
}

void RenderOptions::Check() const {
  if (width < 16 || width > 3840)
    throw Error("width " + std::to_string(width) + " is outside 16..3840");
  if (height < 16 || height > 2160)
    throw Error("height " + std::to_string(height) + " is outside 16..2160");
  if (samples < 1 || samples > 16)
    throw Error("samples " + std::to_string(samples) + " is outside 1..16");
  if (!std::isfinite(orbit_yaw) || !std::isfinite(orbit_pitch))
    throw Error("the orbit angles must be finite");
  if (pinhole) {
    const Intrinsics& k = pinhole->intrinsics;
    if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.fy))
      throw Error("pinhole: the focal lengths must be positive (fx " + std::to_string(k.fx) +
                  ", fy " + std::to_string(k.fy) + ")");
    if (pinhole->distortion.k1 != 0.0 || pinhole->distortion.k2 != 0.0)
      throw Error("pinhole: the renderer draws without lens distortion (k1 and k2 must be 0)");
  }
}

namespace {

// The preset (and orbit) framed around the mesh; its depth range from the distance to the target.
Framing FramePreset(const Mesh& mesh, const RenderOptions& options) {
  // Frame the face when the mesh has one, else everything.
  Box3f box;
  const Part* narrow = mesh.FindPart(PartRole::kCentralFace);
  const bool face_framed =
      options.camera == CameraPreset::kFace || options.camera == CameraPreset::kPortrait;
  if (face_framed && narrow != nullptr) {
    for (int32_t v : narrow->vertices) box.extend(mesh.positions.row(v).transpose());
  } else if (const Part* face = mesh.FindPart(PartRole::kFace)) {
    for (int32_t v : face->vertices) box.extend(mesh.positions.row(v).transpose());
  } else {
    box = BoundingBox(mesh.positions);
  }
  if (box.isEmpty()) box.extend(Vec3f::Zero());
  constexpr float kFovDeg = 25.0f;  // vertical field of view
  struct {
    Vec3f eye, target, up = Vec3f::UnitY();
  } camera;
  const Vec3f size = box.sizes();
  camera.target = box.center();
  float height = std::max(size.y(), 1e-6f);
  float yaw = 0.0f;
  switch (options.camera) {
    case CameraPreset::kFront:
      break;
    case CameraPreset::kThreeQuarterLeft:
      yaw = 35.0f;
      break;
    case CameraPreset::kThreeQuarterRight:
      yaw = -35.0f;
      break;
    case CameraPreset::kProfileLeft:
      yaw = 90.0f;
      break;
    case CameraPreset::kProfileRight:
      yaw = -90.0f;
      break;
    case CameraPreset::kMouth: {
      // Nose to chin, placed by points that hardly move (the nose's base, the outer eye
      // corners) so that the framing does not follow the lips from pose to pose.
      const Landmark* nose = mesh.FindLandmark("nose_base");
      const Landmark* left = mesh.FindLandmark("left_eye_outer_corner");
      const Landmark* right = mesh.FindLandmark("right_eye_outer_corner");
      if (nose != nullptr && left != nullptr && right != nullptr) {
        const float scale =
            (mesh.positions.row(left->vertex) - mesh.positions.row(right->vertex)).norm();
        camera.target = Vec3f(mesh.positions.row(nose->vertex)) - Vec3f(0.0f, 0.33f * scale, 0.0f);
        height = 0.85f * scale;
      } else {
        camera.target = box.center() - Vec3f(0.0f, 0.22f * size.y(), 0.0f);
        height = 0.3f * size.y();
      }
      break;
    }
    case CameraPreset::kFace:
      height *= 0.92f;  // the box is the face itself
      break;
    case CameraPreset::kPortrait:
      // The face half the frame's height, a little above the middle, the shoulders below.
      camera.target.y() -= 0.2f * size.y();
      height *= 1.7f / 1.12f;
      break;
  }
  if (options.camera != CameraPreset::kMouth && !face_framed) {
    camera.target.y() += 0.08f * size.y();  // the face, not the neck, at the centre
    height *= 0.75f;
  }
  yaw += options.orbit_yaw;
  const float pitch = options.orbit_pitch * kPi / 180.0f, y = yaw * kPi / 180.0f;
  const Vec3f direction(std::sin(y) * std::cos(pitch), std::sin(pitch),
                        std::cos(y) * std::cos(pitch));
  const float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
  // The mouth's framing is its own; the others also fit the face's width.
  const float width = options.camera == CameraPreset::kMouth ? 0.0f : std::max(size.x(), size.z());
  const float fit = std::max(0.5f * height, 0.5f * width * 0.8f / aspect);
  const float distance = fit * 1.12f / std::tan(kFovDeg * kPi / 360.0f) + 0.5f * size.z();
  camera.eye = camera.target + distance * direction;
  Intrinsics k;
  k.fy = k.fx = 0.5 * options.height / std::tan(kFovDeg * kPi / 360.0);
  k.cx = 0.5 * options.width;
  k.cy = 0.5 * options.height;
  return {Camera::LookAt(k, camera.eye.cast<double>(), camera.target.cast<double>(),
                         camera.up.cast<double>()),
          0.05f * distance, 5.0f * distance};
}

// The pinhole; its depth range from the mesh's bounding sphere.
Framing FramePinhole(const Mesh& mesh, const Camera& camera) {
  const Box3f box = BoundingBox(mesh.positions);
  const float depth = static_cast<float>(camera.ToCamera(box.center().cast<double>()).z());
  const float radius = 0.5f * box.diagonal().norm();
  const float far = std::max(1e-3f, depth + 2.0f * radius);
  const float near = std::max(1e-3f * far, depth - 2.0f * radius);
  return {camera, near, far};
}

Framing Frame(const Mesh& mesh, const RenderOptions& options) {
  return options.pinhole ? FramePinhole(mesh, *options.pinhole) : FramePreset(mesh, options);
}

}  // namespace

Camera FrameCamera(const Mesh& mesh, const RenderOptions& options) {
  return Frame(mesh, options).camera;
}

struct Renderer::Impl {
  internal::EglContext context;
  GLuint programs[3][2] = {};  // [shading][alpha test]
  GLuint wire_program = 0;     // one colour (the wireframe)
  GLuint background = 0, vao = 0, empty_vao = 0;
  GLuint overlay_program = 0, overlay_vao = 0, overlay_buffer = 0;
  GLuint position_buffer = 0, normal_buffer = 0, color_buffer = 0, index_buffer = 0;
  // The uploaded topology: triangles grouped by material.
  size_t topology_key = 0;
  Triangles triangles;
  struct Range {
    Appearance look;
    GLsizei first = 0, count = 0;
    bool alpha_test = false;  // some of its vertices are cut (cornea, lower lashes)
  };
  std::vector<Range> ranges;
  Positions normals;
  // Framebuffers for the current size.
  int width = 0, height = 0, samples = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;

  void Upload(const Mesh& mesh);
  void Resize(int w, int h, int s);
};

void Renderer::Impl::Resize(int w, int h, int s) {
  if (w == width && h == height && s == samples) return;
  if (msaa_fbo) {
    glDeleteFramebuffers(1, &msaa_fbo);
    glDeleteFramebuffers(1, &resolve_fbo);
    glDeleteRenderbuffers(1, &msaa_color);
    glDeleteRenderbuffers(1, &msaa_depth);
    glDeleteRenderbuffers(1, &resolve_color);
  }
  width = w, height = h, samples = s;
  glGenFramebuffers(1, &msaa_fbo);
  glGenRenderbuffers(1, &msaa_color);
  glGenRenderbuffers(1, &msaa_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
  glGenFramebuffers(1, &resolve_fbo);
  glGenRenderbuffers(1, &resolve_color);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("the offscreen framebuffer of " + std::to_string(w) + "x" + std::to_string(h) +
                " is not supported");
  }
}

void Renderer::Impl::Upload(const Mesh& mesh) {
  size_t key = static_cast<size_t>(mesh.NumVertices()) * 1000003u +
               mesh.corner_vertices.size() * 31u + mesh.materials.size();
  // The looks and roles choose the colours and the eye paint: another mesh of the same size
  // with other looks must be uploaded again.
  for (const Material& m : mesh.materials) key = key * 31u + static_cast<size_t>(m.look);
  for (const Part& p : mesh.parts)
    key = key * 31u + 3u * static_cast<size_t>(p.role) + static_cast<size_t>(p.side);
  if (key == topology_key && triangles.rows() > 0) return;
  topology_key = key;
  const TriangulatedMesh t = Triangulate(mesh);
  // Group the triangles by material, opaque ones first, see-through ones after.
  std::vector<Appearance> looks;
  for (const Material& m : mesh.materials) looks.push_back(AppearanceOf(m));
  const int default_material = static_cast<int>(looks.size());
  looks.push_back(AppearanceOf(Look::kNone));
  std::vector<int> material_of(t.triangles.rows());
  for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
    const int f = t.face_of_triangle[i];
    const int m = mesh.face_materials.empty() ? -1 : mesh.face_materials[f];
    material_of[i] = m < 0 ? default_material : m;
  }
  std::vector<int> order(looks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return looks[a].alpha > looks[b].alpha; });
  triangles.resize(t.triangles.rows(), 3);
  ranges.clear();
  Eigen::Index row = 0;
  for (int m : order) {
    Range range{looks[m], static_cast<GLsizei>(3 * row), 0};
    for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
      if (material_of[i] == m) triangles.row(row++) = t.triangles.row(i);
    }
    range.count = static_cast<GLsizei>(3 * row) - range.first;
    if (range.count > 0 && range.look.alpha > 0.0f) ranges.push_back(range);
  }
  // Per-vertex colours: the material's, with a darker pupil in the middle of each iris.
  std::vector<float> colors(4 * static_cast<size_t>(mesh.NumVertices()), 1.0f);
  for (Eigen::Index i = 0; i < t.triangles.rows(); ++i) {
    const Appearance& look = looks[material_of[i]];
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 3; ++c) colors[4 * t.triangles(i, k) + c] = look.color[c];
    }
  }
  // Eyes as the kit makes them, textured spheres: an inner iris sphere (the part with the iris
  // role, per side) inside a sclera sphere whose front cap is the clear cornea. Without the
  // textures, colour them by the angle from the eye's forward axis (+z at rest; the colours
  // then turn with the eye): pupil within 7 degrees, iris to 28, a dark limbal ring to 30; the
  // sclera's cap within 30 degrees is cut.
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const Part* iris = mesh.FindPart(PartRole::kIris, side);
    const Part* sclera = mesh.FindPart(PartRole::kSclera, side);
    if (iris == nullptr || sclera == nullptr || sclera->vertices.empty()) continue;
    Vec3f centre = Vec3f::Zero();
    for (int32_t v : sclera->vertices) centre += mesh.positions.row(v).transpose();
    centre /= static_cast<float>(sclera->vertices.size());
    // The eye's axis: toward the iris (so a mesh first seen looking sideways is coloured right).
    Vec3f forward = Vec3f::Zero();
    for (int32_t v : iris->vertices) forward += Vec3f(mesh.positions.row(v)) - centre;
    forward = forward.squaredNorm() > 0.0f ? Vec3f(forward.normalized()) : Vec3f::UnitZ();
    auto angle = [&](int32_t v) {
      const Vec3f d = (Vec3f(mesh.positions.row(v)) - centre).normalized();
      return std::acos(std::clamp(d.dot(forward), -1.0f, 1.0f)) * 180.0f / kPi;
    };
    for (int32_t v : iris->vertices) {
      const float a = angle(v);
      const float pupil = a < 6.0f ? 1.0f : a < 7.5f ? (7.5f - a) / 1.5f : 0.0f;
      const float ring = a < 26.0f ? 0.0f : std::min((a - 26.0f) / 3.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {
        float& value = colors[4 * v + c];
        value = value * (1.0f - pupil) * (1.0f - 0.75f * ring) + 0.02f * pupil;
      }
    }
    for (int32_t v : sclera->vertices) {
      if (angle(v) < 30.0f) colors[4 * v + 3] = 0.0f;
    }
    // The lower lash cards, untextured, read as a grey crescent under the eye: leave them out
    // and keep the upper lashes' dark line.
    if (const Part* lashes = mesh.FindPart(PartRole::kLashes, side)) {
      for (int32_t v : lashes->vertices) {
        if (mesh.positions(v, 1) < centre.y()) colors[4 * v + 3] = 0.0f;
      }
    }
  }
  internal::PaintFaceDetails(mesh, &colors);
  for (Range& range : ranges) {
    for (GLsizei i = range.first; i < range.first + range.count && !range.alpha_test; ++i) {
      range.alpha_test = colors[4 * static_cast<size_t>(triangles.data()[i]) + 3] < 0.5f;
    }
  }
  // Opaque ranges without cuts first (early depth testing culls what they hide), then the cut
  // ones, then the see-through ones.
  std::stable_sort(ranges.begin(), ranges.end(), [](const Range& a, const Range& b) {
    const int ka = a.look.alpha < 1.0f ? 2
                   : a.alpha_test      ? 1
                                       : 0,
              kb = b.look.alpha < 1.0f ? 2
                   : b.alpha_test      ? 1
                                       : 0;
    return ka < kb;
  });
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, color_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(colors.size() * sizeof(float)),
               colors.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(2);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(int)),
               triangles.data(), GL_STATIC_DRAW);
}

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  const char* kVersions[3] = {"#version 330 core\n#define SHADING 0\n",
                              "#version 330 core\n#define SHADING 1\n",
                              "#version 330 core\n#define SHADING 2\n"};
  for (int shading = 0; shading < 3; ++shading) {
    const char* version = kVersions[shading];
    r.programs[shading][0] =
        Link({Compile(GL_VERTEX_SHADER, {version, kVertexShader, kLighting}),
              Compile(GL_FRAGMENT_SHADER, {version, kFragmentShader, kLighting})});
    r.programs[shading][1] = Link({Compile(GL_VERTEX_SHADER, {version, kVertexShader, kLighting}),
                                   Compile(GL_FRAGMENT_SHADER, {version, "#define ALPHA_TEST\n",
                                                                kFragmentShader, kLighting})});
  }
  r.wire_program = Link({Compile(GL_VERTEX_SHADER, {kVersions[0], kVertexShader, kLighting}),
                         Compile(GL_FRAGMENT_SHADER, {kVersions[0], "#define OVERRIDE\n",
                                                      kFragmentShader, kLighting})});
  r.background = Link({Compile(GL_VERTEX_SHADER, {kBackgroundVertex}),
                       Compile(GL_FRAGMENT_SHADER, {kBackgroundFragment})});
  r.overlay_program = Link({Compile(GL_VERTEX_SHADER, {kOverlayVertex}),
                            Compile(GL_FRAGMENT_SHADER, {kOverlayFragment})});
  glGenVertexArrays(1, &r.overlay_vao);
  glGenBuffers(1, &r.overlay_buffer);
  glGenVertexArrays(1, &r.vao);
  glGenVertexArrays(1, &r.empty_vao);
  glGenBuffers(1, &r.position_buffer);
  glGenBuffers(1, &r.normal_buffer);
  glGenBuffers(1, &r.color_buffer);
  glGenBuffers(1, &r.index_buffer);
}

Renderer::~Renderer() = default;

std::string Renderer::Description() const {
  impl_->context.MakeCurrent();
  return std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
         reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

Image Renderer::Render(const Mesh& mesh, const RenderOptions& options) {
  options.Check();
  Impl& r = *impl_;
  r.context.MakeCurrent();
  r.Resize(options.width, options.height, options.samples);
  r.Upload(mesh);
  // Positions and normals change every frame (normals recomputed from the posed positions).
  ComputeVertexNormals(mesh.positions, r.triangles, &r.normals);
  glBindVertexArray(r.vao);
  glBindBuffer(GL_ARRAY_BUFFER, r.position_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.positions.size() * sizeof(float)),
               mesh.positions.data(), GL_STREAM_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, r.normal_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(r.normals.size() * sizeof(float)),
               r.normals.data(), GL_STREAM_DRAW);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);

  glBindFramebuffer(GL_FRAMEBUFFER, r.msaa_fbo);
  glViewport(0, 0, options.width, options.height);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // The background is drawn after the opaque surfaces, behind them (depth 0.999, no depth
  // writes), so that it shades only the pixels they leave; then come the see-through parts.
  auto background = [&] {
    glDepthFunc(GL_LESS);
    glDepthMask(GL_FALSE);
    glUseProgram(r.background);
    glUniform3fv(glGetUniformLocation(r.background, "top"), 1, options.background_top.data());
    glUniform3fv(glGetUniformLocation(r.background, "bottom"), 1, options.background_bottom.data());
    glBindVertexArray(r.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glBindVertexArray(r.vao);
  };
  bool background_drawn = false;

  const Framing framing = Frame(mesh, options);
  const Eigen::Matrix4f view = GlView(framing.camera);
  const Eigen::Matrix4f projection = GlProjection(framing, options.width, options.height);
  auto setup = [&](GLuint program) {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, projection.data());
  };
  glBindVertexArray(r.vao);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);
  GLuint current = 0;
  for (const Impl::Range& range : r.ranges) {
    const bool blend = range.look.alpha < 1.0f;
    if (blend && !background_drawn) {  // ranges come opaque first
      background();
      background_drawn = true;
      current = 0;
    }
    const GLuint program = r.programs[static_cast<int>(options.shading)][range.alpha_test];
    if (program != current) setup(current = program);
    // Closed opaque surfaces hide their back faces: skip them (cards and cut surfaces are
    // seen from both sides).
    if (!blend && !range.alpha_test) glEnable(GL_CULL_FACE);
    if (blend) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
    }
    glUniform1f(glGetUniformLocation(program, "specular"), range.look.specular);
    glUniform1f(glGetUniformLocation(program, "shininess"), range.look.shininess);
    glUniform1f(glGetUniformLocation(program, "wrap"), range.look.wrap);
    glUniform1f(glGetUniformLocation(program, "alpha"), range.look.alpha);
    glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(static_cast<uintptr_t>(range.first) * sizeof(int)));
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  if (!background_drawn) background();
  if (options.wireframe) {
    const GLuint lines = r.wire_program;
    setup(lines);
    const GLint alpha = glGetUniformLocation(lines, "alpha");
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    const Vec3f line(0.05f, 0.05f, 0.08f);
    glUniform3fv(glGetUniformLocation(lines, "override_color"), 1, line.data());
    glUniform1f(alpha, 1.0f);
    for (const Impl::Range& range : r.ranges) {
      if (range.look.alpha < 1.0f) continue;
      glDrawElements(GL_TRIANGLES, range.count, GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(static_cast<uintptr_t>(range.first) * sizeof(int)));
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  }
  if (!options.overlay.empty()) {
    std::vector<float> lines;
    lines.reserve(options.overlay.size() * 12);
    for (const OverlayLine& line : options.overlay) {
      for (const Vec3f* p : {&line.from, &line.to}) {
        lines.insert(lines.end(),
                     {p->x(), p->y(), p->z(), line.color.x(), line.color.y(), line.color.z()});
      }
    }
    glDisable(GL_DEPTH_TEST);
    glUseProgram(r.overlay_program);
    glUniformMatrix4fv(glGetUniformLocation(r.overlay_program, "view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(glGetUniformLocation(r.overlay_program, "projection"), 1, GL_FALSE,
                       projection.data());
    glBindVertexArray(r.overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, r.overlay_buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(lines.size() * sizeof(float)),
                 lines.data(), GL_STREAM_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(2 * options.overlay.size()));
    glEnable(GL_DEPTH_TEST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve_fbo);
  glBlitFramebuffer(0, 0, options.width, options.height, 0, 0, options.width, options.height,
                    GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.resolve_fbo);
  Image image{options.width, options.height,
              std::vector<uint8_t>(static_cast<size_t>(options.width) * options.height * 3)};
  std::vector<uint8_t> rgba(static_cast<size_t>(options.width) * options.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, options.width, options.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  for (int y = 0; y < options.height; ++y) {  // OpenGL's rows run bottom to top
    const uint8_t* src =
        rgba.data() + 4 * static_cast<size_t>(options.height - 1 - y) * options.width;
    uint8_t* dst = image.rgb.data() + 3 * static_cast<size_t>(y) * options.width;
    for (int x = 0; x < options.width; ++x) {  // byte by byte: 3x faster than std::copy here
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  if (glGetError() != GL_NO_ERROR) throw Error("OpenGL reported an error while rendering");
  return image;
}

}  // namespace facies
