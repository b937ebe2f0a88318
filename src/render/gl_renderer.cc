// The OpenGL 3.3 backend: a GPU through EGL where there is one (llvmpipe when asked for).
#include <epoxy/gl.h>

#include <vector>

#include "backend.h"
#include "egl_context.h"
#include "facies/core/error.h"
#include "facies/core/normals.h"
#include "framing.h"
#include "scene.h"

namespace facies::internal {
namespace {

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

}  // namespace

class GlBackend final : public Backend {
 public:
  explicit GlBackend(std::unique_ptr<EglContext> context);
  std::string Description() const override;
  Image Render(const Mesh& mesh, const RenderOptions& options) override;

 private:
  void Upload(const Mesh& mesh);
  void Resize(int w, int h, int s);

  std::unique_ptr<EglContext> context_;
  GLuint programs[3][2] = {};  // [shading][alpha test]
  GLuint wire_program = 0;     // one colour (the wireframe)
  GLuint background = 0, vao = 0, empty_vao = 0;
  GLuint overlay_program = 0, overlay_vao = 0, overlay_buffer = 0;
  GLuint position_buffer = 0, normal_buffer = 0, color_buffer = 0, index_buffer = 0;
  Scene scene;  // the uploaded topology
  Positions normals;
  // Framebuffers for the current size.
  int width = 0, height = 0, samples = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
};

void GlBackend::Resize(int w, int h, int s) {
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

void GlBackend::Upload(const Mesh& mesh) {
  if (!scene.Update(mesh)) return;
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, color_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.colors.size() * sizeof(float)),
               scene.colors.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(2);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(scene.triangles.size() * sizeof(int)),
               scene.triangles.data(), GL_STATIC_DRAW);
}

GlBackend::GlBackend(std::unique_ptr<EglContext> context) : context_(std::move(context)) {
  GlBackend& r = *this;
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

std::string GlBackend::Description() const {
  context_->MakeCurrent();
  return std::string("OpenGL ") + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
         reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

Image GlBackend::Render(const Mesh& mesh, const RenderOptions& options) {
  GlBackend& r = *this;
  r.context_->MakeCurrent();
  r.Resize(options.width, options.height, options.samples);
  r.Upload(mesh);
  // Positions and normals change every frame (normals recomputed from the posed positions).
  ComputeVertexNormals(mesh.positions, r.scene.triangles, &r.normals);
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
  for (const SceneRange& range : r.scene.ranges) {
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
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(range.count), GL_UNSIGNED_INT,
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
    for (const SceneRange& range : r.scene.ranges) {
      if (range.look.alpha < 1.0f) continue;
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(range.count), GL_UNSIGNED_INT,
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

std::unique_ptr<Backend> MakeGlBackend(bool hardware_only) {
  auto context = std::make_unique<EglContext>();
  if (hardware_only) {
    const std::string name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    for (const char* software : {"llvmpipe", "softpipe", "Software Rasterizer", "SWR"}) {
      if (name.find(software) != std::string::npos) return nullptr;
    }
  }
  return std::make_unique<GlBackend>(std::move(context));
}

}  // namespace facies::internal
