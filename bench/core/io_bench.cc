// Loading the built-in head: from its stored form (GLB) against the kit's OBJ (tinyobjloader),
// side by side in one run. Also the other readers and writers on the same head.
#include <benchmark/benchmark.h>
#include <tiny_obj_loader.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "facies/core/io/gltf.h"
#include "facies/core/io/obj.h"
#include "facies/core/io/ply.h"
#include "facies/model/ict_head.h"

namespace {

namespace fs = std::filesystem;
const fs::path kData = FACIES_TEST_DATA_DIR;
const fs::path kKitObj = kData / "ict-facekit" / "generic_neutral_mesh.obj";

fs::path Scratch(const std::string& name) {
  return fs::temp_directory_path() / ("facies_bench_" + name);
}

// The stored form: what LoadBuiltinHead() reads.
void BM_LoadBuiltinHeadGlb(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(facies::LoadBuiltinHead(kData));
}
BENCHMARK(BM_LoadBuiltinHeadGlb)->Unit(benchmark::kMillisecond);

// Baseline: the kit's OBJ through facies' reader (tinyobjloader plus facies' checks).
void BM_LoadHeadObj(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(facies::ReadObj(kKitObj));
}
BENCHMARK(BM_LoadHeadObj)->Unit(benchmark::kMillisecond);

// Baseline: tinyobjloader alone on the same file, read from disk.
void BM_TinyObjLoaderOnly(benchmark::State& state) {
  for (auto _ : state) {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, kKitObj.c_str(),
                     kKitObj.parent_path().c_str(), /*triangulate=*/false);
    benchmark::DoNotOptimize(attrib.vertices.data());
  }
}
BENCHMARK(BM_TinyObjLoaderOnly)->Unit(benchmark::kMillisecond);

void BM_ReadHeadPlyBinary(benchmark::State& state) {
  const fs::path path = Scratch("head.ply");
  facies::WritePly(facies::LoadBuiltinHead(kData), path);
  for (auto _ : state) benchmark::DoNotOptimize(facies::ReadPly(path));
  fs::remove(path);
}
BENCHMARK(BM_ReadHeadPlyBinary)->Unit(benchmark::kMillisecond);

void BM_WriteHeadGlb(benchmark::State& state) {
  const facies::Mesh head = facies::LoadBuiltinHead(kData);
  const fs::path path = Scratch("head.glb");
  for (auto _ : state) facies::WriteGltf(head, path);
  fs::remove(path);
}
BENCHMARK(BM_WriteHeadGlb)->Unit(benchmark::kMillisecond);

void BM_WriteHeadObj(benchmark::State& state) {
  const facies::Mesh head = facies::LoadBuiltinHead(kData);
  const fs::path path = Scratch("head.obj");
  for (auto _ : state) facies::WriteObj(head, path);
  fs::remove(path);
  fs::remove(fs::path(path).replace_extension(".mtl"));
}
BENCHMARK(BM_WriteHeadObj)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
