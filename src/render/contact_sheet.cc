#include "facies/render/contact_sheet.h"

#include <stb_easy_font.h>

#include <algorithm>

#include "facies/core/check.h"
#include "facies/core/error.h"

namespace facies {
namespace {

void FillRect(Image* image, int x0, int y0, int x1, int y1, const uint8_t color[3], float opacity) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, image->width),
  y1 = std::min(y1, image->height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = image->rgb.data() + 3 * (static_cast<size_t>(y) * image->width + x);
      for (int c = 0; c < 3; ++c)
        p[c] = static_cast<uint8_t>((1.0f - opacity) * p[c] + opacity * color[c]);
    }
  }
}

// stb_easy_font gives axis-aligned quads; each is filled as a rectangle.
void DrawText(Image* image, int x, int y, const std::string& text, int scale) {
  std::vector<char> buffer(text.size() * 300 + 64);
  std::string copy = text;
  const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  const int width = stb_easy_font_width(copy.data()), height = stb_easy_font_height(copy.data());
  const uint8_t band[3] = {0, 0, 0}, white[3] = {255, 255, 255};
  FillRect(image, x - 3, y - 3, x + scale * width + 3, y + scale * height + 2, band, 0.55f);
  const float* v = reinterpret_cast<const float*>(buffer.data());
  for (int q = 0; q < quads; ++q, v += 16) {  // 4 vertices of x, y, z, colour
    const float qx0 = std::min(v[0], v[8]), qx1 = std::max(v[0], v[8]);
    const float qy0 = std::min(v[1], v[9]), qy1 = std::max(v[1], v[9]);
    FillRect(image, x + static_cast<int>(scale * qx0), y + static_cast<int>(scale * qy0),
             x + static_cast<int>(scale * qx1), y + static_cast<int>(scale * qy1), white, 1.0f);
  }
}

}  // namespace

Image ContactSheet(const std::vector<Image>& tiles, const std::vector<std::string>& labels,
                   int columns) {
  if (tiles.empty()) throw Error("a contact sheet needs at least one image");
  FACIES_CHECK(labels.size() == tiles.size() && columns > 0);
  const int w = tiles[0].width, h = tiles[0].height;
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int cols = std::min(columns, static_cast<int>(tiles.size()));
  Image sheet{cols * w, rows * h,
              std::vector<uint8_t>(static_cast<size_t>(cols) * w * rows * h * 3, 20)};
  for (size_t i = 0; i < tiles.size(); ++i) {
    FACIES_CHECK(tiles[i].width == w && tiles[i].height == h);
    const int ox = static_cast<int>(i % cols) * w, oy = static_cast<int>(i / cols) * h;
    for (int y = 0; y < h; ++y) {
      std::copy_n(tiles[i].rgb.data() + 3 * static_cast<size_t>(y) * w, 3 * w,
                  sheet.rgb.data() + 3 * (static_cast<size_t>(oy + y) * sheet.width + ox));
    }
    DrawText(&sheet, ox + 6, oy + 6, labels[i], std::max(1, w / 128));
  }
  return sheet;
}

}  // namespace facies

namespace facies {
namespace {

Image RenderTiles(int count, const std::function<Mesh(int)>& tile,
                  const std::vector<std::string>& labels, const SheetOptions& options,
                  Renderer* renderer) {
  options.render.Check();
  std::vector<Image> tiles;
  tiles.reserve(count);
  if (options.progress) options.progress(0, count);
  for (int i = 0; i < count; ++i) {
    tiles.push_back(renderer->Render(tile(i), options.render));
    if (options.progress) options.progress(i + 1, count);
  }
  return ContactSheet(tiles, labels, std::max(1, options.columns));
}

}  // namespace

Image RenderPoseSheet(const Rig& rig, const std::vector<NamedPose>& poses,
                      const SheetOptions& options, Renderer* renderer) {
  std::vector<std::string> labels;
  for (const NamedPose& pose : poses) labels.push_back(pose.label);
  return RenderTiles(
      static_cast<int>(poses.size()), [&](int i) { return rig.Pose(poses[i].params); }, labels,
      options, renderer);
}

Image RenderMeshSheet(const std::vector<Mesh>& meshes, const std::vector<std::string>& labels,
                      const SheetOptions& options, Renderer* renderer) {
  return RenderTiles(
      static_cast<int>(meshes.size()), [&](int i) { return meshes[i]; }, labels, options, renderer);
}

}  // namespace facies
