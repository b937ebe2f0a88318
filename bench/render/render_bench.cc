// Frames per second at 1280x720 of the built-in head: rendering alone, rendering + encoding,
// and encoding alone (the baseline), in one binary.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "facies/model/ict_head.h"
#include "facies/render/renderer.h"
#include "facies/render/video_writer.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

// 1280x720, 4x multisampling; the benchmarks' argument is the shading (0 flat, 1 Gouraud,
// 2 Phong).
RenderOptions Hd(int64_t shading) {
  RenderOptions options;
  options.width = 1280;
  options.height = 720;
  options.shading = static_cast<Shading>(shading);
  return options;
}

struct Shared {
  Shared() : head(LoadBuiltinHead(kData)) {}
  Mesh head;
  Renderer renderer;
};

Shared& Get() {
  static Shared shared;
  return shared;
}

void BM_Render720p(benchmark::State& state) {
  Shared& s = Get();
  const RenderOptions options = Hd(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(s.renderer.Render(s.head, options));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Render720p)->Arg(2)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same at 320x180: what does not scale with pixels (vertex work, uploads, read-back).
void BM_RenderSmall(benchmark::State& state) {
  Shared& s = Get();
  RenderOptions options = Hd(2);
  options.width = 320;
  options.height = 180;
  for (auto _ : state) benchmark::DoNotOptimize(s.renderer.Render(s.head, options));
}
BENCHMARK(BM_RenderSmall)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Encode720p(benchmark::State& state) {
  Shared& s = Get();
  const Image frame = s.renderer.Render(s.head, Hd(2));
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "facies_bench_encode.mp4";
  VideoWriter writer(path, frame.width, frame.height, VideoOptions{});
  for (auto _ : state) writer.Write(frame);
  writer.Finish();
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Encode720p)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_RenderAndEncode720p(benchmark::State& state) {
  Shared& s = Get();
  const RenderOptions options = Hd(state.range(0));
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "facies_bench_both.mp4";
  VideoWriter writer(path, options.width, options.height, VideoOptions{});
  for (auto _ : state) writer.Write(s.renderer.Render(s.head, options));
  writer.Finish();
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncode720p)
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
