// The CPU backend against the GL one and against itself: the same picture on every instruction
// set and thread count, watertight coverage, depth, blending and multisampling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "facies/render/renderer.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

RenderOptions Options(int width = 320, int height = 240) {
  RenderOptions options;
  options.width = width;
  options.height = height;
  return options;
}

// The mean absolute difference per channel and the share of channels off by more than 32.
struct Difference {
  double mean = 0.0, far = 0.0;
};
Difference Compare(const Image& a, const Image& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  Difference d;
  if (a.rgb.size() != b.rgb.size()) return {255.0, 1.0};
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const int e = std::abs(static_cast<int>(a.rgb[i]) - static_cast<int>(b.rgb[i]));
    d.mean += e;
    d.far += e > 32;
  }
  d.mean /= static_cast<double>(a.rgb.size());
  d.far /= static_cast<double>(a.rgb.size());
  return d;
}

// A renderer forced onto one instruction set's kernels (FACIES_CPU_ISA is read when a CPU
// renderer is made).
Image RenderWith(const char* isa, int threads, const Mesh& mesh, const RenderOptions& options) {
  struct Forced {
    explicit Forced(const char* isa) { setenv("FACIES_CPU_ISA", isa, 1); }
    ~Forced() { unsetenv("FACIES_CPU_ISA"); }
  } forced(isa);
  Renderer renderer(RenderBackend::kCpu, threads);
  return renderer.Render(mesh, options);
}

bool HasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

TEST(CpuRasterizerTest, TheSamePictureOnEveryInstructionSetAndThreadCount) {
  const Mesh& head = test::BuiltinHead();
  RenderOptions options = Options();
  options.camera = CameraPreset::kThreeQuarterLeft;
  for (Shading shading : {Shading::kPhong, Shading::kGouraud, Shading::kFlat}) {
    options.shading = shading;
    options.wireframe = shading == Shading::kFlat;
    const Image reference = RenderWith("sse2", 1, head, options);
    EXPECT_EQ(RenderWith("sse2", 3, head, options).rgb, reference.rgb) << ToString(shading);
    EXPECT_EQ(RenderWith("sse4.1", 2, head, options).rgb, reference.rgb) << ToString(shading);
    if (HasAvx2()) {
      EXPECT_EQ(RenderWith("avx2", 1, head, options).rgb, reference.rgb) << ToString(shading);
      EXPECT_EQ(RenderWith("avx2", 2, head, options).rgb, reference.rgb) << ToString(shading);
    }
  }
  EXPECT_THAT(test::ErrorOf([] { RenderWith("neon", 1, Mesh(), Options()); }),
              HasSubstr("FACIES_CPU_ISA=neon: expected avx2, sse4.1 or sse2"));
}

TEST(CpuRasterizerTest, DrawsWhatTheGlBackendDraws) {
  Renderer gl(RenderBackend::kGl), cpu(RenderBackend::kCpu);
  const Rig& rig = test::DefaultRig();
  RigParams smile = rig.Neutral();
  smile.values[rig.FindParam("jaw_open")] = 0.4f;
  const Mesh posed = rig.Pose(smile);
  for (CameraPreset camera :
       {CameraPreset::kPortrait, CameraPreset::kMouth, CameraPreset::kProfileRight}) {
    for (Shading shading : {Shading::kPhong, Shading::kGouraud, Shading::kFlat}) {
      RenderOptions options = Options();
      options.camera = camera;
      options.shading = shading;
      const Difference d = Compare(gl.Render(posed, options), cpu.Render(posed, options));
      EXPECT_LT(d.mean, 1.5) << ToString(camera) << " " << ToString(shading);
      EXPECT_LT(d.far, 0.005) << ToString(camera) << " " << ToString(shading);
    }
  }
  RenderOptions wire = Options();
  wire.wireframe = true;
  const Difference d = Compare(gl.Render(posed, wire), cpu.Render(posed, wire));
  EXPECT_LT(d.mean, 6.0);
}

// A flat square of 2 x n x n triangles facing the camera, filling the middle of the image.
Mesh Grid(int n, float opacity) {
  Mesh mesh;
  mesh.positions.resize((n + 1) * (n + 1), 3);
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      // Slightly irregular, so that edges fall at every subpixel offset.
      const float jx = (x % 3 - 1) * 0.13f / n, jy = (y % 5 - 2) * 0.07f / n;
      mesh.positions.row(y * (n + 1) + x) << -1.0f + 2.0f * x / n + (x > 0 && x < n ? jx : 0),
          -1.0f + 2.0f * y / n + (y > 0 && y < n ? jy : 0), 0.0f;
    }
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const int a = y * (n + 1) + x;
      mesh.AddFace({a, a + 1, a + n + 2});
      mesh.AddFace({a, a + n + 2, a + n + 1});
    }
  }
  Material m;
  m.name = "plate";
  m.diffuse = Vec3f(0.9f, 0.2f, 0.2f);
  m.opacity = opacity;
  mesh.materials.push_back(m);
  mesh.face_materials.assign(mesh.NumFaces(), 0);
  return mesh;
}

RenderOptions Straight(int samples) {
  RenderOptions options = Options(200, 200);
  options.samples = samples;
  options.shading = Shading::kFlat;  // one colour over the whole flat grid
  options.background_top = options.background_bottom = Vec3f(0.0f, 0.0f, 1.0f);
  options.pinhole =
      Camera::LookAt({400.0, 400.0, 100.0, 100.0}, {0.0, 0.0, 4.0}, {0, 0, 0}, {0, 1, 0});
  return options;
}

TEST(CpuRasterizerTest, SharedEdgesAreDrawnOnceAndLeaveNoGaps) {
  Renderer cpu(RenderBackend::kCpu, 2);
  for (int samples : {1, 4}) {
    for (float opacity : {1.0f, 0.5f}) {
      const Image image = cpu.Render(Grid(40, opacity), Straight(samples));
      // The grid fills the image. A gap would show the blue background, an edge drawn twice
      // would blend twice where the plate is see-through: either makes a step between
      // neighbours, where the lighting varies smoothly.
      const uint8_t* centre = image.Pixel(100, 100);
      EXPECT_GT(centre[0], 90) << "the plate is drawn";
      int steps = 0;
      for (int y = 20; y < 180; ++y) {
        for (int x = 20; x < 180; ++x) {
          for (int k = 0; k < 3; ++k) {
            steps += std::abs(image.Pixel(x, y)[k] - image.Pixel(x + 1, y)[k]) > 2;
            steps += std::abs(image.Pixel(x, y)[k] - image.Pixel(x, y + 1)[k]) > 2;
          }
        }
      }
      EXPECT_EQ(steps, 0) << samples << " samples, opacity " << opacity;
      if (opacity < 1.0f) {
        EXPECT_GT(centre[2], 60) << "the background shows through";
      }
    }
  }
}

TEST(CpuRasterizerTest, TheNearerSurfaceWinsInAnyOrderAndEdgesAreSmooth) {
  Renderer cpu(RenderBackend::kCpu, 1);
  Mesh back = Grid(2, 1.0f), front = Grid(2, 1.0f);
  front.positions *= 0.5f;
  front.positions.col(2).array() += 0.5f;
  front.materials[0].diffuse = Vec3f(0.2f, 0.9f, 0.2f);
  auto merged = [](const Mesh& first, const Mesh& second) {
    Mesh m = first;
    const int offset = static_cast<int>(m.NumVertices());
    m.positions.conservativeResize(offset + second.NumVertices(), 3);
    m.positions.bottomRows(second.NumVertices()) = second.positions;
    m.materials.push_back(second.materials[0]);
    for (int f = 0; f < second.NumFaces(); ++f) {
      std::vector<int32_t> face;
      for (int32_t v : second.Face(f)) face.push_back(v + offset);
      m.AddFace(face);
      m.face_materials.push_back(1);
    }
    return m;
  };
  const Mesh green_last = merged(back, front);
  const Mesh green_first = merged(front, back);
  for (const Mesh* mesh : {&green_last, &green_first}) {
    const Image image = cpu.Render(*mesh, Straight(4));
    const uint8_t* centre = image.Pixel(100, 100);
    EXPECT_GT(centre[1], centre[0] + 60);                              // green in front
    EXPECT_GT(image.Pixel(20, 100)[0], image.Pixel(20, 100)[1] + 60);  // red around it
  }
  // Multisampling: a slanted edge has pixels between the plate's colour and the background.
  Mesh tilted = Grid(1, 1.0f);
  tilted.positions.col(0) *= 0.5f;
  tilted.positions.col(0) += 0.2f * tilted.positions.col(1);
  for (int samples : {1, 2, 4, 8, 16}) {
    const Image image = cpu.Render(tilted, Straight(samples));
    const uint8_t* plate = image.Pixel(100, 100);
    int between = 0;
    for (int y = 100; y < 120; ++y) {
      for (int x = 0; x < 200; ++x) {
        const uint8_t* p = image.Pixel(x, y);
        between += p[2] > plate[2] + 20 && p[2] < 235;
      }
    }
    if (samples == 1) {
      EXPECT_EQ(between, 0) << samples;
    } else {
      EXPECT_GE(between, 20) << samples;
    }
  }
}

TEST(CpuRasterizerTest, AutoNeverTakesASoftwareGl) {
  Renderer automatic;
  if (automatic.backend() == RenderBackend::kGl) {
    EXPECT_THAT(automatic.Description(), ::testing::Not(HasSubstr("llvmpipe")));
  } else {
    EXPECT_EQ(automatic.backend(), RenderBackend::kCpu);
    EXPECT_THAT(automatic.Description(), HasSubstr("CPU rasterizer"));
  }
  EXPECT_EQ(Renderer(RenderBackend::kCpu, 3).Description().find("3 threads") != std::string::npos,
            true);
}

}  // namespace
}  // namespace facies
