// End to end: the built-in head rendered from three known cameras, the landmarks and some
// reference points measured by projection, and `facies reconstruct` (ReconstructHead) building
// a textured, rigged head from the photos and the measurements; the documents `calibrate` and
// `triangulate` write.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "facies/capture/capture_documents.h"
#include "facies/capture/reconstruct_head.h"
#include "facies/capture/two_photo.h"
#include "facies/core/image.h"
#include "facies/core/io/mesh_io.h"
#include "facies/render/renderer.h"
#include "support/cli.h"
#include "support/default_rig.h"
#include "support/synthetic_capture.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The built-in head rendered from three known cameras, with a project naming the photos and
// what was measured in them: rendered once, for every test here.
struct RenderedPhotos {
  test::TempDir dir;
  test::SyntheticCapture s;
  std::vector<Image> images;

  RenderedPhotos() {
    const Mesh& head = test::BuiltinHead();
    test::SyntheticOptions options;
    options.num_cameras = 3;
    options.spread_deg = 70.0;
    options.noise_px = 0.3;
    options.num_random_points = 40;
    s = test::MakeSyntheticCapture(head, options);
    Renderer renderer;
    nlohmann::json photos = nlohmann::json::array();
    for (size_t c = 0; c < s.cameras.size(); ++c) {
      RenderOptions render;
      render.width = 1280;
      render.height = 960;
      render.pinhole = s.cameras[c];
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
  }
};

const RenderedPhotos& Photos() {
  static const RenderedPhotos photos;
  return photos;
}

// The head is the built-in one again (its landmarks were measured): RMS over the face, mm.
double FaceErrorMm(const Mesh& me) {
  const Mesh& head = test::BuiltinHead();
  const Part& face = head.GetPart("face");
  double sum = 0.0;
  for (int v : face.vertices) sum += (me.positions.row(v) - head.positions.row(v)).squaredNorm();
  return 10.0 * std::sqrt(sum / face.vertices.size());
}

// The mean difference (of 255 levels) between the texture and the front photo at the same
// surface points, over the points both see; `compared` gets how many.
double TextureErrorLevels(const Mesh& me, const Image& texture, int* compared) {
  const Mesh& head = test::BuiltinHead();
  const Part& face = head.GetPart("face");
  const Camera& front = Photos().s.cameras[1];
  const Image& photo = Photos().images[1];
  *compared = 0;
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
    const uint8_t* b = photo.Pixel(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
    for (int k = 0; k < 3; ++k) error += std::abs(a[k] - b[k]) / 3.0;
    ++*compared;
  }
  return *compared > 0 ? error / *compared : 0.0;
}

TEST(ReconstructTest, ATexturedHeadFromRenderedPhotos) {
  const test::TempDir& dir = Photos().dir;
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
  ASSERT_EQ(me.NumVertices(), test::BuiltinHead().NumVertices());
  EXPECT_LT(FaceErrorMm(me), 2.0);
  // Textured: the skin's materials name the PNG, and the texture shows what the front photo
  // shows at the same surface points.
  bool named = false;
  for (const Material& m : me.materials) named = named || m.diffuse_map == "me.png";
  EXPECT_TRUE(named);
  int compared = 0;
  EXPECT_LT(TextureErrorLevels(me, ReadImage(dir / "me.png"), &compared), 25.0);
  ASSERT_GT(compared, 20);

  // The library call behind the command gives the same head and texture.
  ReconstructOptions options;
  options.texture_file = "me.png";
  const PersonalHead head = ReconstructHead(ReadCaptureProject(dir / "project.json"), options);
  EXPECT_EQ(head.mesh.positions, me.positions);
  EXPECT_EQ(head.texture.rgb, ReadImage(dir / "me.png").rgb);
}

TEST(ReconstructTest, TheLibraryCallReportsInsteadOfPrinting) {
  const CaptureProject project = ReadCaptureProject(Photos().dir / "project.json");
  ReconstructOptions options;
  options.texture_file = "textures/me.png";
  options.texture.size = 256;
  const PersonalHead head = ReconstructHead(project, options);
  const ReconstructSummary& summary = head.summary;
  EXPECT_EQ(summary.solution.cameras.size(), 3u);
  EXPECT_TRUE(summary.solution.bundle_adjusted);
  EXPECT_THAT(summary.solution.warnings,
              Contains(HasSubstr("'lonely' is measured in only one photo ('view2')")));
  EXPECT_THAT(summary.warnings, ElementsAre("'nose_tipp' is not one of the 68 landmarks (did you "
                                            "mean 'nose_tip'?): triangulated, not used for the "
                                            "head"));
  EXPECT_GT(summary.landmarks, 40);  // those two photos or more show
  EXPECT_LT(summary.fit.rms_final, 1e-2);
  EXPECT_GT(summary.face_scale, 0.0f);
  EXPECT_EQ(summary.textured_photos, 3);
  EXPECT_GT(summary.texture.seen, 0.3);
  EXPECT_LT(FaceErrorMm(head.mesh), 2.0);
  EXPECT_EQ(head.texture.width, 256);
  EXPECT_EQ(head.texture.height, 256);
  int compared = 0;
  EXPECT_LT(TextureErrorLevels(head.mesh, head.texture, &compared), 30.0);
  EXPECT_GT(compared, 20);
  int named = 0;
  for (const Material& m : head.mesh.materials) {
    if (m.diffuse_map.empty()) continue;
    EXPECT_EQ(m.diffuse_map, "textures/me.png");
    EXPECT_EQ(m.diffuse, Vec3f::Ones());
    ++named;
  }
  EXPECT_GT(named, 0);

  // Without images: no texture, no file name needed, the materials untouched.
  CaptureProject bare = project;
  for (CapturePhoto& photo : bare.photos) photo.image.clear();
  const PersonalHead untextured = ReconstructHead(bare, summary.solution, {});
  EXPECT_TRUE(untextured.texture.rgb.empty());
  EXPECT_EQ(untextured.summary.textured_photos, 0);
  EXPECT_EQ(untextured.mesh.positions, head.mesh.positions);
  for (const Material& m : untextured.mesh.materials) EXPECT_TRUE(m.diffuse_map.empty());

  // Bad input: clear errors.
  EXPECT_THAT(test::ErrorOf([&] { ReconstructHead(project, summary.solution, {}); }),
              HasSubstr("texture_file: needed"));
  ReconstructOptions bad;
  bad.fit.iterations = 0;
  EXPECT_THAT(test::ErrorOf([&] { bad.Check(); }), HasSubstr("fit.iterations"));
  // Two landmarks left, one of them behind a camera, and the misspelt one: the error says why.
  std::string behind;
  for (const Landmark& l : test::BuiltinHead().landmarks) {
    if (l.name != "nose_tip" && summary.solution.points.contains(l.name)) behind = l.name;
  }
  ASSERT_FALSE(behind.empty());
  CaptureSolution few = summary.solution;
  std::erase_if(few.points, [&](const auto& p) {
    return p.first != "nose_tip" && p.first != behind && p.first != "nose_tipp";
  });
  few.points.at(behind).behind = true;
  const std::string message = test::ErrorOf([&] { ReconstructHead(bare, few, {}); });
  EXPECT_THAT(message, HasSubstr("a head needs at least 4 of the 68 landmarks"));
  EXPECT_THAT(message, HasSubstr("found 1"));
  EXPECT_THAT(message, HasSubstr("'" + behind + "' triangulates behind a camera: not used"));
  EXPECT_THAT(message, HasSubstr("'nose_tipp' is not one of the 68 landmarks"));
}

TEST(ReconstructTest, TheCamerasAndPointsDocuments) {
  const test::TempDir& dir = Photos().dir;
  test::CliRun run = test::Facies("calibrate project.json -o cameras.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const CaptureProject project = ReadCaptureProject(dir / "project.json");
  CaptureProject calibrate_only = project;
  calibrate_only.bundle_adjust = false;
  const std::string cameras = test::ReadBytes(dir / "cameras.json");
  EXPECT_EQ(cameras, CamerasDocument(project, SolveCapture(calibrate_only)));
  const nlohmann::json c = nlohmann::json::parse(cameras);
  EXPECT_EQ(c["facies_cameras"], 1);
  ASSERT_EQ(c["cameras"].size(), 3u);
  EXPECT_EQ(c["cameras"][0]["photo"], "view0");
  for (const char* key : {"K", "R", "t", "distortion", "P", "rms_px"})
    EXPECT_TRUE(c["cameras"][2].contains(key)) << key;
  EXPECT_EQ(c["cameras"][1]["P"].size(), 3u);
  EXPECT_EQ(c["cameras"][1]["P"][0].size(), 4u);

  run = test::Facies("triangulate project.json -o points.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string points = test::ReadBytes(dir / "points.json");
  EXPECT_EQ(points, PointsDocument(SolveCapture(project)));
  const nlohmann::json p = nlohmann::json::parse(points);
  EXPECT_EQ(p["facies_points"], 1);
  EXPECT_EQ(p["points"]["nose_tip"]["x"].size(), 3u);
  EXPECT_TRUE(p["points"]["nose_tip"]["flags"].is_array());
  EXPECT_FALSE(p["points"].contains("lonely"));

  run = test::Facies("triangulate project.json --two-photo view1,view2 -o two.json", dir);
  ASSERT_EQ(run.code, 0) << run.err;
  const std::vector<TwoPhotoPoint> both = TwoPhotoPoints(project, "view1", "view2");
  EXPECT_EQ(test::ReadBytes(dir / "two.json"), PointsDocument(both, TwoPhotoReconstruct(both)));
  EXPECT_EQ(nlohmann::json::parse(test::ReadBytes(dir / "two.json"))["units"],
            "front-photo pixels");
  run = test::Facies("triangulate project.json --two-photo view1,veiw2", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("unknown photo 'veiw2'"));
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
