// An 8-bit RGB image, rows top to bottom; reading it from PNG or JPEG, writing it as PNG.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace facies {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, row 0 at the top

  const uint8_t* Pixel(int x, int y) const {
    return rgb.data() + 3 * (static_cast<size_t>(y) * width + x);
  }
};

// Writes a PNG (stb_image_write) atomically; throws facies::Error naming the path.
void WritePng(const Image& image, const std::filesystem::path& path);
// Reads a PNG or JPEG (or BMP, TGA: whatever stb_image decodes) as RGB; throws facies::Error
// naming the path when it is missing or not an image.
Image ReadImage(const std::filesystem::path& path);

}  // namespace facies
