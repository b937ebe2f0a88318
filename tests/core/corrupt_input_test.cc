// Readers on damaged files: every damaged copy either reads as a valid mesh or throws
// facies::Error; nothing crashes or reads out of bounds (scripts/test runs this under
// AddressSanitizer and UndefinedBehaviorSanitizer).
#include <gtest/gtest.h>

#include <random>

#include "facies/core/io/gltf.h"
#include "facies/core/io/obj.h"
#include "facies/core/io/ply.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

// Damaged copies of `bytes`: flipped bytes, a cut, a duplicated slice; deterministic.
std::vector<std::string> Damage(const std::string& bytes, uint64_t seed, int count) {
  std::mt19937_64 engine(seed);
  std::vector<std::string> copies;
  for (int i = 0; i < count; ++i) {
    std::string copy = bytes;
    const size_t at = engine() % copy.size();
    switch (i % 3) {
      case 0:
        for (int k = 0; k < 4; ++k)
          copy[(at + k * 7) % copy.size()] ^= static_cast<char>(1 + engine() % 255);
        break;
      case 1:
        copy.resize(at);
        break;
      case 2:
        copy.insert(at, copy.substr(engine() % copy.size(), 1 + engine() % 16));
        break;
    }
    copies.push_back(std::move(copy));
  }
  return copies;
}

template <typename Read>
void ExpectNoCrash(const std::string& bytes, Read read) {
  int valid = 0, refused = 0;
  for (const std::string& copy : Damage(bytes, 42, 300)) {
    try {
      const Mesh mesh = read(copy);
      mesh.Validate("re-check");
      ++valid;
    } catch (const Error&) {
      ++refused;
    }
  }
  EXPECT_EQ(valid + refused, 300);
  EXPECT_GT(refused, 0);
}

TEST(CorruptInputTest, Obj) {
  test::TempDir dir;
  WriteObj(test::MakeCube(), dir / "c.obj");
  ExpectNoCrash(test::ReadBytes(dir / "c.obj"),
                [](const std::string& b) { return ReadObjFromString(b, "c.obj"); });
}

TEST(CorruptInputTest, PlyBinaryAndAscii) {
  test::TempDir dir;
  WritePly(test::MakeCube(), dir / "b.ply", PlyEncoding::kBinaryLittleEndian);
  WritePly(test::MakeCube(), dir / "a.ply", PlyEncoding::kAscii);
  for (const char* name : {"b.ply", "a.ply"}) {
    ExpectNoCrash(test::ReadBytes(dir / name),
                  [](const std::string& b) { return ReadPlyFromString(b, "x.ply"); });
  }
}

TEST(CorruptInputTest, Glb) {
  test::TempDir dir;
  WriteGltf(test::MakeCube(), dir / "c.glb");
  ExpectNoCrash(test::ReadBytes(dir / "c.glb"),
                [](const std::string& b) { return ReadGltfFromMemory(b, "c.glb").mesh; });
}

}  // namespace
}  // namespace facies
