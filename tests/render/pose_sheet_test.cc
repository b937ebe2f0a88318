#include <gtest/gtest.h>

#include "facies/render/contact_sheet.h"
#include "support/default_rig.h"

namespace facies {
namespace {

TEST(PoseSheetTest, EachPoseIsATileOfTheGrid) {
  const Rig& rig = test::DefaultRig();
  const std::vector<NamedPose> poses = CatalogPoses(rig, PoseCatalog::kParams, {"jaw_open"});
  std::vector<NamedPose> two = {{"rest", rig.Neutral()}, poses.front()};
  SheetOptions options;
  options.render.width = options.render.height = 64;
  options.render.camera = CameraPreset::kMouth;
  options.columns = 2;
  int tiles = 0;
  options.progress = [&tiles](int done, int total) {
    EXPECT_EQ(total, 2);
    tiles = done;
  };
  Renderer renderer;
  const Image sheet = RenderPoseSheet(rig, two, options, &renderer);
  EXPECT_EQ(tiles, 2);
  ASSERT_EQ(sheet.width, 128);
  ASSERT_EQ(sheet.height, 64);
  // The open jaw's tile differs from the rest's below the labels.
  long difference = 0;
  for (int y = 24; y < 64; ++y) {
    for (int x = 0; x < 64; ++x)
      difference += std::abs(sheet.Pixel(x, y)[0] - sheet.Pixel(64 + x, y)[0]);
  }
  EXPECT_GT(difference, 64 * 40 * 5);
}

}  // namespace
}  // namespace facies
