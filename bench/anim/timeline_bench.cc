// Sampling a 60 s timeline of 80 tracks at 60 fps (3,601 frames) against the default rig,
// against evaluating the same tracks by a linear scan for each key segment (the baseline).
#include <benchmark/benchmark.h>

#include <random>

#include "facies/anim/timeline_sampler.h"
#include "facies/model/ict_head.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

struct Fixture {
  Fixture()
      : rig(Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), LoadBuiltinHead(kData))) {
    // 80 tracks: every rig parameter plus action units and ARKit shapes, a key every 0.25 s
    // with mixed interpolations.
    std::vector<std::string> names;
    for (const RigParam& p : rig.params()) names.push_back(p.name);
    for (const char* au : {"au:1", "au:2", "au:4", "au:6", "au:12", "au:15", "au:26"})
      names.push_back(au);
    for (const char* shape : {"arkit:jawOpen", "arkit:mouthSmileLeft", "arkit:eyeBlinkRight"})
      names.push_back(shape);
    names.push_back("emotion:happiness");
    std::mt19937_64 engine(1);
    Layer base{"base", LayerMode::kAdditive, 1.0f, {}, {}, {}},
        top{"top", LayerMode::kOverride, 0.5f, {"mouth"}, {}, {}};
    for (size_t i = 0; i < 80; ++i) {
      Track track{names[i % names.size()], {}};
      for (int k = 0; k <= 240; ++k) {
        Key key;
        key.time = 0.25 * k;
        key.value = static_cast<float>((engine() % 1000) / 1000.0);
        key.interpolation = static_cast<KeyInterpolation>(k % 4);
        track.keys.push_back(key);
      }
      (i < names.size() ? base : top).tracks.push_back(std::move(track));
    }
    timeline.duration = 60.0;
    timeline.layers = {base, top};
  }
  Rig rig;
  Timeline timeline;
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

void BM_SampleMinute(benchmark::State& state) {
  const TimelineSampler sampler(Shared().timeline, Shared().rig);
  RigParams params;
  const int frames = sampler.NumFrames(60.0);
  for (auto _ : state) {
    for (int f = 0; f < frames; ++f) {
      sampler.Sample(f / 60.0, &params);
      benchmark::DoNotOptimize(params.values.data());
    }
  }
  state.counters["frames"] = frames;
}
BENCHMARK(BM_SampleMinute)->Unit(benchmark::kMillisecond);

// Baseline: the same tracks with each key segment found by a linear scan from the start.
void BM_SampleMinuteLinearScan(benchmark::State& state) {
  const Timeline& timeline = Shared().timeline;
  float sink = 0.0f;
  for (auto _ : state) {
    for (int f = 0; f <= 3600; ++f) {
      const double t = f / 60.0;
      for (const Layer& layer : timeline.layers) {
        for (const Track& track : layer.tracks) {
          size_t i = 0;
          while (i + 1 < track.keys.size() && track.keys[i + 1].time <= t) ++i;
          Track segment{track.name,
                        {track.keys[i], track.keys[std::min(i + 1, track.keys.size() - 1)]}};
          sink += segment.Evaluate(t);
        }
      }
    }
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_SampleMinuteLinearScan)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
