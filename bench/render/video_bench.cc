// The video pipeline at 1280x720: 90 frames of the built-in head posed, rendered and encoded
// by RenderAnimationVideo with the writer's queue (pipelined: frame k encoded while frame k + 1
// is posed and rendered) against the same frames written on the caller's thread (queue 0, the
// serial baseline); x264 presets and threads at matched quality (docs/performance.md, "Video
// encoding"); and `facies say` of a 10 s sentence to a 720p30 MP4, end to end.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "facies/anim/animation.h"
#include "facies/model/ict_head.h"
#include "facies/render/animation_video.h"
#include "facies/rig/rig_spec.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

struct Shared {
  Shared()
      : head(LoadBuiltinHead(kData)),
        rig(Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), head)) {
    // 3 s at 30 fps: the jaw opens and closes twice, the lips pucker, a blink.
    animation.timeline.duration = 2.99;
    animation.timeline.fps = 30.0;
    Layer keys{"keys", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    keys.tracks.push_back({"jaw_open",
                           {MakeKey(0.0, 0.0f), MakeKey(0.7, 0.8f), MakeKey(1.4, 0.0f),
                            MakeKey(2.1, 0.6f), MakeKey(2.99, 0.0f)}});
    keys.tracks.push_back(
        {"orbicularis_oris", {MakeKey(0.0, 0.0f), MakeKey(1.5, 0.7f), MakeKey(2.99, 0.0f)}});
    animation.timeline.layers.push_back(std::move(keys));
  }
  Mesh head;
  Rig rig;
  Animation animation;
  Renderer renderer;  // the default: kAuto, min(2, cores) threads
  Renderer one_thread{RenderBackend::kAuto, 1};
};

Shared& Get() {
  static Shared shared;
  return shared;
}

// {name, crf}: veryfast at the old default's CRF and the two faster presets at the CRF that
// matches its SSIM on the talking-head clip (bench/render/video_presets.sh).
struct Preset {
  const char* name;
  int crf;
};
constexpr Preset kPresets[] = {{"veryfast", 20}, {"superfast", 27}, {"ultrafast", 26}};

// Arguments: the writer's queue (0: serial), the preset (index into kPresets), x264's threads
// (0: x264's choice), the renderer's threads (0: the default renderer; 1: one thread, which
// leaves a core to the encoder as a GPU would).
void BM_RenderEncode90(benchmark::State& state) {
  Shared& s = Get();
  RenderOptions options;
  options.width = 1280;
  options.height = 720;
  VideoOptions video;
  video.queue = static_cast<int>(state.range(0));
  video.preset = kPresets[state.range(1)].name;
  video.crf = kPresets[state.range(1)].crf;
  video.encoder_threads = static_cast<int>(state.range(2));
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "facies_bench_video.mp4";
  Renderer* renderer = state.range(3) == 1 ? &s.one_thread : &s.renderer;
  int frames = 0;
  for (auto _ : state)
    frames += RenderAnimationVideo(s.animation, s.rig, options, 30.0, path, renderer, {}, video);
  std::filesystem::remove(path);
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(video.queue == 0 ? "serial " : "pipelined ") + video.preset + " crf " +
                 std::to_string(video.crf) + ", x264 threads " +
                 (video.encoder_threads == 0 ? "auto" : std::to_string(video.encoder_threads)) +
                 "; " + renderer->Description());
}
BENCHMARK(BM_RenderEncode90)
    ->ArgNames({"queue", "preset", "x264_threads", "render_threads"})
    ->Args({0, 0, 0, 0})  // the serial baseline: the old writer's defaults
    ->Args({3, 0, 0, 0})  // pipelined, the same encoder
    ->Args({3, 0, 1, 0})
    ->Args({3, 1, 0, 0})
    ->Args({3, 1, 1, 0})
    ->Args({3, 2, 0, 0})
    ->Args({3, 2, 1, 0})
    ->Args({0, 0, 0, 1})  // a one-thread renderer: a core left for the encoder
    ->Args({3, 0, 0, 1})
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

#ifdef FACIES_CLI_PATH
// `facies say` of a 9.8 s sentence (294 frames) to a 1280x720 30 fps MP4 with its voice: the
// whole job as a user runs it (synthesis, coarticulation, posing, rendering, encoding, muxing).
void BM_Say10sTo720pMp4(benchmark::State& state) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "facies_bench_say.mp4";
  const std::string command =
      std::string("'") + FACIES_CLI_PATH +
      "' say 'Good morning. Today I will show you how a face moves when it speaks: the lips "
      "close for every b and p, the jaw opens on the vowels, and the eyes keep blinking all the "
      "while.' -o '" +
      out.string() + "' > /dev/null 2>&1";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) state.SkipWithError("facies say failed");
  }
  std::filesystem::remove(out);
  state.counters["fps"] = benchmark::Counter(294.0 * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Say10sTo720pMp4)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
