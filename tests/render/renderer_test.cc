#include "facies/render/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "facies/model/ict_head.h"
#include "support/default_rig.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kGolden =
    std::filesystem::path(FACIES_TEST_SOURCE_DIR) / "data" / "golden";

// One renderer per backend for the whole test program (a GL context is slow to make).
Renderer& SharedRenderer(RenderBackend backend) {
  static Renderer gl(RenderBackend::kGl), cpu(RenderBackend::kCpu);
  return backend == RenderBackend::kGl ? gl : cpu;
}

// The tests that draw run on both backends: the same goldens and expectations for each.
class BackendTest : public ::testing::TestWithParam<RenderBackend> {
 protected:
  Renderer& SharedRenderer() { return facies::SharedRenderer(GetParam()); }
};

RenderOptions Small(CameraPreset camera = CameraPreset::kFront, Shading shading = Shading::kPhong) {
  RenderOptions options;
  options.width = options.height = 256;
  options.camera = camera;
  options.shading = shading;
  return options;
}

Vec2f PixelOf(const Camera& camera, const Vec3f& point) {
  return camera.Project(point.cast<double>()).cast<float>();
}

// A tolerant comparison, so that llvmpipe and GPUs both pass: the mean difference and the share
// of pixels that differ by more than a clear step.
void ExpectSimilar(const Image& image, const std::filesystem::path& golden_path) {
  if (std::getenv("FACIES_UPDATE_GOLDEN") != nullptr) WritePng(image, golden_path);
  const Image golden = ReadImage(golden_path);
  ASSERT_EQ(golden.width, image.width);
  ASSERT_EQ(golden.height, image.height);
  double total = 0.0;
  size_t far = 0;
  for (size_t i = 0; i < image.rgb.size(); ++i) {
    const int d = std::abs(static_cast<int>(image.rgb[i]) - static_cast<int>(golden.rgb[i]));
    total += d;
    far += d > 32;
  }
  EXPECT_LT(total / image.rgb.size(), 4.0) << golden_path;
  EXPECT_LT(static_cast<double>(far) / image.rgb.size(), 0.02) << golden_path;
}

TEST_P(BackendTest, GoldenImagesOfTheBuiltInHead) {
  const Mesh& head = test::BuiltinHead();
  ExpectSimilar(SharedRenderer().Render(head, Small()), kGolden / "front_phong.png");
  ExpectSimilar(
      SharedRenderer().Render(head, Small(CameraPreset::kThreeQuarterLeft, Shading::kGouraud)),
      kGolden / "three_quarter_gouraud.png");
  ExpectSimilar(SharedRenderer().Render(head, Small(CameraPreset::kProfileLeft, Shading::kFlat)),
                kGolden / "profile_flat.png");
  ExpectSimilar(SharedRenderer().Render(test::DefaultRig().Pose([] {
    RigParams p = test::DefaultRig().Neutral();
    p.values[test::DefaultRig().FindParam("jaw_open")] = 0.6f;
    return p;
  }()),
                                        Small(CameraPreset::kMouth)),
                kGolden / "mouth_open.png");
}

TEST_P(BackendTest, EveryPartShowsWhereItProjects) {
  const Mesh& head = test::BuiltinHead();
  const RenderOptions options = Small();
  const Image image = SharedRenderer().Render(head, options);
  const Camera camera = FrameCamera(head, options);
  auto at = [&](const Vec3f& p) {
    const Vec2f pixel = PixelOf(camera, p);
    return image.Pixel(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
  };
  // The pupils are dark, the irises bluish, the cheeks skin-coloured (red above blue).
  for (std::string_view iris : {ict_part::kIrisLeft, ict_part::kIrisRight}) {
    Vec3f front = Vec3f::Zero();
    float best = -1e9f;
    for (int32_t v : head.GetPart(iris).vertices) {
      if (head.positions(v, 2) > best) best = head.positions(v, 2), front = head.positions.row(v);
    }
    // Around where the front of the eye projects: a dark pupil and bluish iris pixels.
    const Vec2f centre = PixelOf(camera, front);
    int darkest = 765, bluish = 0;
    for (int dy = -6; dy <= 6; ++dy) {
      for (int dx = -6; dx <= 6; ++dx) {
        const uint8_t* p =
            image.Pixel(static_cast<int>(centre.x()) + dx, static_cast<int>(centre.y()) + dy);
        darkest = std::min(darkest, p[0] + p[1] + p[2]);
        bluish += p[2] > p[0] + 15;
      }
    }
    EXPECT_LT(darkest, 120) << iris;
    EXPECT_GT(bluish, 5) << iris;
  }
  const uint8_t* cheek =
      at(head.positions.row(IctLandmarkVertex(kJawLeft3)).transpose() + Vec3f(-1.5f, 1.0f, 1.5f));
  EXPECT_GT(cheek[0], cheek[2] + 20);
  // The background is its gradient, lighter at the top.
  EXPECT_GT(image.Pixel(2, 2)[2], image.Pixel(2, 253)[2]);
}

// A small square facing the camera, centred on `centre`, and four lone vertices (not drawn)
// that make the preset frame the square off the image's centre.
Mesh SmallSquare(const Vec3f& centre, float half) {
  Mesh mesh;
  mesh.positions.resize(8, 3);
  mesh.positions << -half, -half, 0, half, -half, 0, half, half, 0, -half, half, 0, -1, -1, 0, 1,
      -1, 0, 1, 1, 0, -1, 1, 0;
  for (int v = 0; v < 4; ++v) mesh.positions.row(v) += centre.transpose();
  mesh.AddFace({0, 1, 2, 3});  // counter-clockwise seen from +z
  mesh.AddFace({3, 2, 1, 0});  // and from -z
  return mesh;
}

// The centre of the pixels that are not the background (each row's first pixel).
Vec2f DrawnCentre(const Image& image) {
  Vec2f sum = Vec2f::Zero();
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      int d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(image.Pixel(x, y)[k] - image.Pixel(0, y)[k]);
      if (d > 60) sum += Vec2f(x + 0.5f, y + 0.5f), ++n;
    }
  }
  EXPECT_GT(n, 4);
  return sum / std::max(n, 1);
}

TEST_P(BackendTest, TheCameraProjectsWhereTheRendererDraws) {
  // A preset's camera, off-centre (x right and y down in the image: the subject's left is on
  // the right from the front, world up is image up).
  const Mesh square = SmallSquare(Vec3f(0.4f, 0.3f, 0.0f), 0.03f);
  RenderOptions options = Small();
  options.samples = 1;
  const Camera camera = FrameCamera(square, options);
  const Vec2f drawn = DrawnCentre(SharedRenderer().Render(square, options));
  const Vec2f projected = PixelOf(camera, Vec3f(0.4f, 0.3f, 0.0f));
  EXPECT_GT(projected.x(), 128.0f);
  EXPECT_LT(projected.y(), 128.0f);
  EXPECT_LT((drawn - projected).norm(), 0.5f)
      << drawn.transpose() << " vs " << projected.transpose();
  // A calibrated camera with its principal point off the centre, unequal focal lengths and
  // skew, in a wide image.
  const Mesh near = SmallSquare(Vec3f(-0.2f, 0.1f, 0.0f), 0.04f);
  options.width = 200;
  options.height = 120;
  options.pinhole = Camera::LookAt({300, 280, 90.3, 70.6, 4}, {0.3, 0.4, 5}, {0, 0, 0}, {0, 1, 0});
  EXPECT_EQ(FrameCamera(near, options).Projection(), options.pinhole->Projection());
  const Vec2f seen = DrawnCentre(SharedRenderer().Render(near, options));
  const Vec2f expected = PixelOf(*options.pinhole, Vec3f(-0.2f, 0.1f, 0.0f));
  EXPECT_LT((seen - expected).norm(), 0.5f) << seen.transpose() << " vs " << expected.transpose();
  // Lens distortion is not drawn: refused.
  options.pinhole->distortion.k1 = 0.1;
  EXPECT_THAT(test::ErrorOf([&] { options.Check(); }), HasSubstr("pinhole: the renderer draws"));
}

TEST_P(BackendTest, MuscleOverlayDrawsOverTheFace) {
  const Rig& rig = test::DefaultRig();
  RenderOptions options = Small();
  for (size_t m = 0; m < rig.spec().muscles.size(); ++m) {
    const auto outline = rig.MuscleOutline(static_cast<int>(m));
    // A ring of 24 segments, and the axis (linear), the pull (sheet) or the two semi-axes.
    EXPECT_EQ(outline.size(), rig.spec().muscles[m].Is<SphincterMuscleSpec>() ? 26u : 25u);
    for (const auto& [from, to] : outline)
      options.overlay.push_back({from, to, Vec3f(0.0f, 1.0f, 0.0f)});
  }
  const Image image = SharedRenderer().Render(rig.rest(), options);
  int green = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x)
      green += image.Pixel(x, y)[1] > 200 && image.Pixel(x, y)[0] < 60;
  }
  EXPECT_GT(green, 500);
  // The orbicularis oris' ring surrounds the mouth: the mouth's centre projects inside it.
  const int oris = rig.FindParam("orbicularis_oris");
  const auto ring = rig.MuscleOutline(oris);
  const Camera camera = FrameCamera(rig.rest(), options);
  const Vec2f mouth =
      PixelOf(camera, rig.rest().positions.row(IctLandmarkVertex(kUpperLipInnerCenter)));
  float left = 1e9f, right = -1e9f;
  for (const auto& [from, to] : ring) {
    const Vec2f p = PixelOf(camera, from);
    left = std::min(left, p.x()), right = std::max(right, p.x());
  }
  EXPECT_LT(left, mouth.x());
  EXPECT_GT(right, mouth.x());
}

TEST_P(BackendTest, LooksComeFromRolesNotNames) {
  // The built-in head with every part and material renamed, roles and looks kept, renders
  // exactly as the head does (a pinhole camera, since the presets frame the face by name).
  const Mesh& head = test::BuiltinHead();
  Mesh renamed = head;
  for (size_t i = 0; i < renamed.parts.size(); ++i) renamed.parts[i].name = "p" + std::to_string(i);
  for (size_t i = 0; i < renamed.materials.size(); ++i)
    renamed.materials[i].name = "m" + std::to_string(i);
  RenderOptions options = Small();
  options.pinhole = Camera::LookAt({500.0, 500.0, 128.0, 128.0}, Eigen::Vector3d(0.0, 3.0, 80.0),
                                   Eigen::Vector3d(0.0, 3.0, 0.0), Eigen::Vector3d::UnitY());
  const Image expected = SharedRenderer().Render(head, options);
  SharedRenderer().Render(test::MakeCube(), options);  // so that the next upload is fresh
  const Image image = SharedRenderer().Render(renamed, options);
  EXPECT_EQ(image.rgb, expected.rgb);
  // Without looks the materials show their own (grey) colours: the skin is no longer skin.
  Mesh plain = renamed;
  for (Material& m : plain.materials) m.look = Look::kNone;
  const Image grey = SharedRenderer().Render(plain, options);
  EXPECT_NE(grey.rgb, expected.rgb);
}

TEST_P(BackendTest, AMeshWithLooksGetsTheirColours) {
  // The test cube (materials "red" and "blue") seen from the front, as itself and with looks.
  RenderOptions options = Small();
  auto centre = [&](const Mesh& mesh) {
    const Image image = SharedRenderer().Render(mesh, options);
    const uint8_t* p = image.Pixel(128, 128);
    return Eigen::Vector3i(p[0], p[1], p[2]);
  };
  Mesh cube = test::MakeCube();
  const Eigen::Vector3i own = centre(cube);
  for (Material& m : cube.materials) m.look = Look::kIris;
  const Eigen::Vector3i iris = centre(cube);
  for (Material& m : cube.materials) m.look = Look::kTeeth;
  const Eigen::Vector3i teeth = centre(cube);
  EXPECT_NE(own, iris);
  EXPECT_GT(iris[2], iris[0] + 20);  // bluish grey
  EXPECT_GT(teeth.minCoeff(), 150);  // ivory
  EXPECT_GT(teeth[0], teeth[2]);
  // A mesh with neither materials nor looks is drawn in a neutral grey.
  Mesh bare = test::MakeCube();
  bare.materials.clear();
  bare.face_materials.clear();
  const Eigen::Vector3i grey = centre(bare);
  EXPECT_LT((grey - Eigen::Vector3i::Constant(grey[1])).cwiseAbs().maxCoeff(), 12);
}

TEST(RendererTest, OptionsAndNamesAreChecked) {
  RenderOptions options;
  options.width = 5000;
  EXPECT_THAT(test::ErrorOf([&] { options.Check(); }), HasSubstr("width 5000 is outside 16..3840"));
  EXPECT_THAT(test::ErrorOf([] { CameraPresetFromString("top"); }),
              HasSubstr("unknown camera 'top'"));
  EXPECT_THAT(test::ErrorOf([] { ShadingFromString("toon"); }),
              HasSubstr("unknown shading 'toon'"));
  EXPECT_EQ(CameraPresetFromString("three-quarter"), CameraPreset::kThreeQuarterLeft);
  EXPECT_THAT(SharedRenderer(RenderBackend::kGl).Description(), HasSubstr("OpenGL"));
  EXPECT_THAT(SharedRenderer(RenderBackend::kCpu).Description(), HasSubstr("CPU rasterizer"));
  EXPECT_EQ(RenderBackendFromString("cpu"), RenderBackend::kCpu);
  EXPECT_THAT(test::ErrorOf([] { RenderBackendFromString("vulkan"); }),
              HasSubstr("unknown render backend 'vulkan' (expected auto, gl or cpu)"));
  EXPECT_THAT(test::ErrorOf([] { Renderer(RenderBackend::kCpu, -1); }),
              HasSubstr("threads -1 are outside 0..256"));
}

INSTANTIATE_TEST_SUITE_P(Backends, BackendTest,
                         ::testing::Values(RenderBackend::kGl, RenderBackend::kCpu),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(ImageTest, PngRoundTripAndErrors) {
  test::TempDir dir;
  Image image{3, 2, {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30, 40, 50, 60, 70, 80, 90}};
  WritePng(image, dir / "a.png");
  const Image back = ReadImage(dir / "a.png");
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_THAT(test::ErrorOf([&] { WritePng(image, dir / "no/a.png"); }),
              HasSubstr("does not exist"));
  test::WriteText(dir / "bad.png", "not a png");
  EXPECT_THAT(test::ErrorOf([&] { ReadImage(dir / "bad.png"); }),
              HasSubstr("bad.png: not an image"));
}

}  // namespace
}  // namespace facies
