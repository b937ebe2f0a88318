// Speech to animation: text -> timeline for a 1,000-word text against espeak-ng's synthesis
// alone (the baseline), and the whole 'facies say' of a 10-second sentence to a 720p MP4
// against the audio's length (real time).
#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "facies/model/ict_head.h"
#include "facies/rig/rig_spec.h"
#include "facies/speech/audio.h"
#include "facies/speech/coarticulation.h"
#include "facies/speech/speak.h"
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

// Runs the shell command once per iteration; its mean wall time, s.
double TimeCommand(benchmark::State& state, const std::string& command, const char* failure) {
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) state.SkipWithError(failure);
  }
  return seconds / static_cast<double>(std::max<int64_t>(state.iterations(), 1));
}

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
  const double seconds = TimeCommand(state, command, "facies say failed");
  std::filesystem::remove(out);
  state.counters["audio_s"] = audio;
  state.counters["x_realtime"] = seconds / audio;
}
BENCHMARK(BM_Say10Seconds720p)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// A minute of recorded speech: everyday sentences in a voice facies does not speak itself.
const Audio& MinuteRecording() {
  static const Audio recording = [] {
    const char* kSentences[] = {
        "I would like to book a table for two people tonight.",
        "Please call me back when you get home from work.",
        "The weather will be warm and sunny all week, so bring a hat.",
        "My brother bought a new car last month, but he parks it on the street.",
        "We met at the museum and walked along the river until the evening.",
    };
    SynthesisOptions voice;
    voice.voice = "en-us+f2";
    voice.rate = 150;
    Audio out;
    for (int i = 0; out.Duration() < 60.0; ++i) {
      const Audio line = Synthesize(kSentences[i % 5], voice).audio;
      out.sample_rate = line.sample_rate;
      out.samples.insert(out.samples.end(), line.samples.begin(), line.samples.end());
      out.samples.resize(out.samples.size() + line.sample_rate / 3, 0.0f);  // a pause
    }
    out.samples.resize(static_cast<size_t>(60.0 * out.sample_rate));
    return out;
  }();
  return recording;
}

// Lip-sync of the minute without a transcript, the models loaded once (as a batch does);
// counters: the recogniser's share (decoding and the phones' alignment) and the rest (the
// words spoken, pauses, visemes, coarticulation), and the whole against real time.
void LipSyncMinute(benchmark::State& state, RecognizerMode mode) {
  const Audio& recording = MinuteRecording();
  RecognizerOptions options;
  options.mode = mode;
  Recognizer recognizer(options);
  SpeakOptions speak;
  speak.life = LifeOptions::Still();
  double recognised = 0.0, total = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const SpokenAnimation spoken = Speak(recording, recognizer, DefaultRig(), speak);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    recognised += spoken.recognition->seconds;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["recognize_s"] = recognised / n;
  state.counters["rest_s"] = (total - recognised) / n;
  state.counters["x_realtime"] = total / n / recording.Duration();
}
void BM_LipSyncMinuteWords(benchmark::State& state) {
  LipSyncMinute(state, RecognizerMode::kWords);
}
BENCHMARK(BM_LipSyncMinuteWords)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
void BM_LipSyncMinutePhonetic(benchmark::State& state) {
  LipSyncMinute(state, RecognizerMode::kPhonetic);
}
BENCHMARK(BM_LipSyncMinutePhonetic)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Loading the word recogniser's models (once per process or batch thread).
void BM_LoadWordRecognizer(benchmark::State& state) {
  for (auto _ : state) Recognizer recognizer;
}
BENCHMARK(BM_LoadWordRecognizer)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The baseline: Rhubarb Lip Sync on the same minute (FACIES_RHUBARB names its binary; skipped
// without it), one thread, its models loaded by each run as its CLI does.
void BM_RhubarbMinute(benchmark::State& state) {
  const char* rhubarb = std::getenv("FACIES_RHUBARB");
  if (rhubarb == nullptr) {
    state.SkipWithError("FACIES_RHUBARB is not set (the path of a Rhubarb Lip Sync binary)");
    return;
  }
  const std::filesystem::path wav = std::filesystem::temp_directory_path() / "facies_minute.wav";
  WriteWav(MinuteRecording(), wav);
  const std::string command = std::string("'") + rhubarb + "' -q --threads 1 -f tsv '" +
                              wav.string() + "' -o /dev/null >/dev/null 2>&1";
  const double seconds = TimeCommand(state, command, "rhubarb failed");
  std::filesystem::remove(wav);
  state.counters["x_realtime"] = seconds / 60.0;
}
BENCHMARK(BM_RhubarbMinute)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
