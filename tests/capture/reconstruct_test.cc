// End to end: the built-in head rendered from three known cameras, the landmarks and some
// reference points measured by projection, and `facies reconstruct` building a textured,
// rigged head from the photos and the measurements.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"
#include "facies/render/renderer.h"
#include "support/cli.h"
#include "support/default_rig.h"
#include "support/synthetic_capture.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

PinholeCamera ToPinhole(const Camera& c) {
  PinholeCamera p;
  p.camera_from_world.setIdentity();
  p.camera_from_world.topLeftCorner<3, 3>() = c.rotation.cast<float>();
  p.camera_from_world.topRightCorner<3, 1>() = c.translation.cast<float>();
  p.fx = static_cast<float>(c.intrinsics.fx);
  p.fy = static_cast<float>(c.intrinsics.fy);
  p.cx = static_cast<float>(c.intrinsics.cx);
  p.cy = static_cast<float>(c.intrinsics.cy);
  return p;
}

TEST(ReconstructTest, ATexturedHeadFromRenderedPhotos) {
  test::TempDir dir;
  const Mesh& head = test::BuiltinHead();
  test::SyntheticOptions options;
  options.num_cameras = 3;
  options.spread_deg = 70.0;
  options.noise_px = 0.3;
  options.num_random_points = 40;
  const test::SyntheticCapture s = test::MakeSyntheticCapture(head, options);
  Renderer renderer;
  nlohmann::json photos = nlohmann::json::array();
  std::vector<Image> images;
  for (size_t c = 0; c < s.cameras.size(); ++c) {
    RenderOptions render;
    render.width = 1280;
    render.height = 960;
    render.pinhole = ToPinhole(s.cameras[c]);
    images.push_back(renderer.Render(head, render));
    const std::string file = "photo" + std::to_string(c) + ".png";
    WritePng(images.back(), dir / file);
    nlohmann::json points = nlohmann::json::object();
    for (const PointObservation& o : s.observations) {
      if (o.camera != static_cast<int>(c)) continue;
      const std::string name =
          o.point < 68 ? head.landmarks[o.point].name : "ref" + std::to_string(o.point);
      points[name] = {o.pixel.x(), o.pixel.y()};
    }
    // A misspelt landmark (in two photos) and a point only one photo shows: warnings.
    if (c < 2) points["nose_tipp"] = points["nose_tip"];
    if (c == 2) points["lonely"] = {100.0, 100.0};
    photos.push_back({{"name", "view" + std::to_string(c)}, {"image", file}, {"points", points}});
  }
  nlohmann::json references = nlohmann::json::object();
  for (size_t p = 68; p < s.points.size(); ++p)
    references["ref" + std::to_string(p)] = {s.points[p].x(), s.points[p].y(), s.points[p].z()};
  test::WriteText(
      dir / "project.json",
      nlohmann::json{{"facies_capture", 1}, {"reference_points", references}, {"photos", photos}}
          .dump(1));

  const test::CliRun run = test::Facies("reconstruct project.json -o me.glb", dir);
  if (const char* keep = std::getenv("FACIES_KEEP_RECONSTRUCTION")) {
    std::filesystem::copy(dir.path(), keep,
                          std::filesystem::copy_options::overwrite_existing |
                              std::filesystem::copy_options::recursive);
  }
  ASSERT_EQ(run.code, 0) << run.err << run.out;
  EXPECT_THAT(run.out, HasSubstr("reprojection RMS"));
  EXPECT_THAT(run.err,
              HasSubstr("'nose_tipp' is not one of the 68 landmarks (did you mean 'nose_tip'?)"));
  EXPECT_THAT(run.err, HasSubstr("'lonely' is measured in only one photo ('view2'): skipped"));
  EXPECT_THAT(run.out, HasSubstr("fitted the head to"));
  const Mesh me = ReadMesh(dir / "me.glb");
  ASSERT_EQ(me.NumVertices(), head.NumVertices());
  // The head is the built-in one again (its landmarks were measured): within 2 mm over the face.
  const Part& face = head.GetPart("face");
  double sum = 0.0;
  for (int v : face.vertices) sum += (me.positions.row(v) - head.positions.row(v)).squaredNorm();
  EXPECT_LT(10.0 * std::sqrt(sum / face.vertices.size()), 2.0);
  // Textured: the skin's materials name the PNG, and the texture shows what the front photo
  // shows at the same surface points.
  bool named = false;
  for (const Material& m : me.materials) named = named || m.diffuse_map == "me.png";
  EXPECT_TRUE(named);
  const Image texture = ReadPng(dir / "me.png");
  const Camera& front = s.cameras[1];
  int compared = 0;
  double error = 0.0;
  for (int f : face.faces) {
    if (f % 97 != 0) continue;
    const int corner = me.face_offsets[f];
    const int v = me.corner_vertices[corner];
    const Eigen::Vector3d p = head.positions.row(v).cast<double>().transpose();
    const Eigen::Vector2d pixel = front.Project(p);
    if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= 1280 || pixel.y() >= 960) continue;
    const Vec2f uv = me.CornerUv(corner);
    const int tx = std::clamp(static_cast<int>(uv.x() * texture.width), 0, texture.width - 1);
    const int ty =
        std::clamp(static_cast<int>((1 - uv.y()) * texture.height), 0, texture.height - 1);
    const uint8_t* a = texture.Pixel(tx, ty);
    const uint8_t* b = images[1].Pixel(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
    for (int k = 0; k < 3; ++k) error += std::abs(a[k] - b[k]) / 3.0;
    ++compared;
  }
  ASSERT_GT(compared, 20);
  EXPECT_LT(error / compared, 25.0);  // mean of 255 levels, over points both see
}

TEST(ReconstructTest, BadProjectsAreClearErrors) {
  test::TempDir dir;
  test::WriteText(dir / "missing.json", R"({"facies_capture": 1, "reference_points": {},
    "photos": [{"name": "front", "image": "nowhere.png", "points": {}}]})");
  auto run = test::Facies("reconstruct missing.json -o me.glb", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("photo 'front'"));
  test::WriteText(dir / "nan.json", R"({"facies_capture": 1,
    "photos": [{"name": "front", "points": {"nose_tip": [NaN, 3]}}]})");
  run = test::Facies("calibrate nan.json", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("nan.json: not valid JSON"));
  test::WriteText(dir / "str.json", R"({"facies_capture": 1,
    "photos": [{"name": "front", "points": {"nose_tip": ["a", 3]}}]})");
  run = test::Facies("calibrate str.json", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("str.json: photos[0].points.nose_tip: expected 2 numbers"));
  EXPECT_FALSE(std::filesystem::exists(dir / "me.glb"));
}

}  // namespace
}  // namespace facies
