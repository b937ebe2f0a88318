// Frames per second at 1280x720 (4x multisampling) of the built-in head, the CPU rasterizer
// side by side with OpenGL in the same run (Mesa's llvmpipe where there is no GPU, with as many
// threads: LP_NUM_THREADS), then rendering + encoding and encoding alone (the baseline).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "facies/model/ict_head.h"
#include "facies/render/renderer.h"
#include "facies/render/video_writer.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

RenderOptions Hd(int64_t shading) {
  RenderOptions options;
  options.width = 1280;
  options.height = 720;
  options.shading = static_cast<Shading>(shading);
  return options;
}

const Mesh& Head() {
  static const Mesh head = LoadBuiltinHead(kData);
  return head;
}

// One renderer per backend and thread count, made on first use. llvmpipe reads LP_NUM_THREADS
// when its EGL display is initialised, so the GL renderer of another thread count replaces the
// last one (the display is terminated with its last context and made again).
Renderer& RendererFor(RenderBackend backend, int threads) {
  static std::map<int, std::unique_ptr<Renderer>> cpu;
  static std::unique_ptr<Renderer> gl;
  static int gl_threads = 0;
  if (backend == RenderBackend::kGl) {
    if (!gl || gl_threads != threads) {
      gl.reset();
      setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
      gl = std::make_unique<Renderer>(RenderBackend::kGl);
      gl_threads = threads;
    }
    return *gl;
  }
  auto& r = cpu[threads];
  if (!r) r = std::make_unique<Renderer>(RenderBackend::kCpu, threads);
  return *r;
}

// Arguments: backend (1 gl, 2 cpu), threads, shading (0 flat, 1 Gouraud, 2 Phong).
void BM_Render720p(benchmark::State& state) {
  const auto backend = static_cast<RenderBackend>(state.range(0));
  Renderer* renderer = nullptr;
  try {
    renderer = &RendererFor(backend, static_cast<int>(state.range(1)));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const RenderOptions options = Hd(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(renderer->Render(Head(), options));
  state.SetLabel(renderer->Description());
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Render720p)
    ->ArgNames({"backend", "threads", "shading"})
    ->Args({2, 1, 2})
    ->Args({1, 1, 2})
    ->Args({2, 2, 2})
    ->Args({1, 2, 2})
    ->Args({2, 1, 1})
    ->Args({2, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same at 320x180: what does not scale with pixels (vertex work, binning, uploads).
void BM_RenderSmall(benchmark::State& state) {
  Renderer& renderer = RendererFor(static_cast<RenderBackend>(state.range(0)), 1);
  RenderOptions options = Hd(2);
  options.width = 320;
  options.height = 180;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(Head(), options));
}
BENCHMARK(BM_RenderSmall)
    ->ArgNames({"backend"})
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Encode720p(benchmark::State& state) {
  const Image frame = RendererFor(RenderBackend::kCpu, 2).Render(Head(), Hd(2));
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

// Arguments: backend (1 gl, 2 cpu), with 2 threads.
void BM_RenderAndEncode720p(benchmark::State& state) {
  Renderer& renderer = RendererFor(static_cast<RenderBackend>(state.range(0)), 2);
  const RenderOptions options = Hd(2);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "facies_bench_both.mp4";
  VideoWriter writer(path, options.width, options.height, VideoOptions{});
  for (auto _ : state) writer.Write(renderer.Render(Head(), options));
  writer.Finish();
  std::filesystem::remove(path);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncode720p)
    ->ArgNames({"backend"})
    ->Arg(2)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
