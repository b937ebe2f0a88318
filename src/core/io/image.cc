#include "facies/core/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include "facies/core/error.h"
#include "facies/core/file.h"

namespace facies {

void WritePng(const Image& image, const std::filesystem::path& path) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(),
                              image.width * 3)) {
    throw Error(path.string() + ": could not encode the PNG");
  }
  WriteFileAtomically(path, bytes);
}

Image ReadImage(const std::filesystem::path& path) {
  const std::string bytes = ReadFileToString(path);
  int width = 0, height = 0, channels = 0;
  unsigned char* pixels =
      stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                            static_cast<int>(bytes.size()), &width, &height, &channels, 3);
  if (pixels == nullptr)
    throw Error(path.string() + ": not an image (PNG, JPEG, BMP, TGA) stb_image reads (" +
                stbi_failure_reason() + ")");
  Image image{width, height,
              std::vector<uint8_t>(pixels, pixels + static_cast<size_t>(width) * height * 3)};
  stbi_image_free(pixels);
  return image;
}

}  // namespace facies
