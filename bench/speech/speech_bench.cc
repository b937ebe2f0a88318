// Speech to animation: text -> timeline for a 1,000-word text against espeak-ng's synthesis
// alone (the baseline), and the whole 'facies say' of a 10-second sentence to a 720p MP4
// against the audio's length (real time).
#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "facies/model/ict_head.h"
#include "facies/rig/rig_spec.h"
#include "facies/speech/coarticulation.h"
#include "facies/speech/synthesizer.h"

namespace {

using namespace facies;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

// 1,000 words of plain English prose, seeded.
std::string ThousandWords() {
  static const char* kWords[] = {"the",     "quick",    "brown",  "fox",       "jumps",  "over",
                                 "a",       "lazy",     "dog",    "while",     "people", "speak",
                                 "about",   "many",     "things", "morning",   "and",    "evening",
                                 "because", "language", "is",     "beautiful", "we",     "travel"};
  std::mt19937 rng(7);
  std::string text;
  for (int i = 0; i < 1000; ++i) {
    text += kWords[rng() % (sizeof(kWords) / sizeof(kWords[0]))];
    text += (i % 12 == 11) ? ". " : " ";
  }
  return text;
}

const Rig& DefaultRig() {
  static const Mesh head = LoadBuiltinHead(kData);
  static const Rig rig = Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), head);
  return rig;
}

void BM_Synthesize1000Words(benchmark::State& state) {
  const std::string text = ThousandWords();
  for (auto _ : state) benchmark::DoNotOptimize(Synthesize(text));
}
BENCHMARK(BM_Synthesize1000Words)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TextToTimeline1000Words(benchmark::State& state) {
  const std::string text = ThousandWords();
  const Rig& rig = DefaultRig();
  for (auto _ : state) {
    const Utterance u = Synthesize(text);
    benchmark::DoNotOptimize(SpeechTimeline(u, ToVisemes(u.phonemes), rig));
  }
}
BENCHMARK(BM_TextToTimeline1000Words)->Unit(benchmark::kMillisecond)->UseRealTime();

// The part after espeak-ng: visemes and coarticulation of the same 1,000 words.
void BM_Coarticulate1000Words(benchmark::State& state) {
  const Utterance u = Synthesize(ThousandWords());
  const Rig& rig = DefaultRig();
  for (auto _ : state) benchmark::DoNotOptimize(SpeechTimeline(u, ToVisemes(u.phonemes), rig));
  state.counters["audio_s"] = u.Duration();
}
BENCHMARK(BM_Coarticulate1000Words)->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole command as a user runs it; counters: the speech's length and the ratio of the
// command's time to it (below 1 is faster than real time).
void BM_Say10Seconds720p(benchmark::State& state) {
  const std::string sentence =
      "This is a sentence of about ten seconds, spoken by the built-in head, rendered at seven "
      "hundred and twenty lines and encoded with its voice, to measure the whole command.";
  const double audio = Synthesize(sentence).Duration();
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "facies_bench_say.mp4";
  const std::string command = std::string("'") + FACIES_CLI_PATH + "' say '" + sentence +
                              "' --size 1280x720 -o '" + out.string() + "' >/dev/null 2>&1";
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) state.SkipWithError("facies say failed");
  }
  std::filesystem::remove(out);
  state.counters["audio_s"] = audio;
  state.counters["x_realtime"] = seconds / state.iterations() / audio;
}
BENCHMARK(BM_Say10Seconds720p)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
