// Lip-sync from a recording, facies against Rhubarb Lip Sync (the peer tool), in the same run:
// espeak-ng recordings with known phone timing (tests/support/lipsync_eval.h) in several voices
// and conditions, each lip-synced by Rhubarb (plain, with a dialog file, phonetic) and by facies
// (transcript, words, words with a dialog hint, phonetic) and scored the same way. Not a Google
// Benchmark: it measures accuracy, and prints a table.
//
//   FACIES_RHUBARB=/path/to/rhubarb lipsync_compare [--sentences N] [--keep]
//
// Without FACIES_RHUBARB only facies' numbers are printed.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "facies/core/error.h"
#include "facies/speech/audio.h"
#include "facies/speech/speak.h"
#include "support/default_rig.h"
#include "support/lipsync_eval.h"

namespace facies {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Everyday speech with many bilabials (p, b, m) and open vowels; the first four are
// tests/speech/lipsync_accuracy_test.cc's.
// Sentences per voice and condition by default: 2 x 4 voices x 3 conditions = 24 recordings,
// each sentence three times, runs in about 10 minutes on two shared cores.
constexpr int kDefaultSentences = 2;
constexpr const char* kSentences[] = {
    "I would like to book a table for two people tonight.",
    "Please call me back when you get home from work.",
    "The weather will be warm and sunny all week, so bring a hat.",
    "My brother bought a new car last month, but he parks it on the street.",
    "Bob and Pam made a big plum pie for the party on Monday.",
    "Can you pass me the map? I think we missed the bus stop.",
    "My mom baked bread this morning, and the whole house smells amazing.",
    "We parked by the bank, then walked past the market to buy some apples.",
};

struct Voice {
  const char* name;    // as printed
  const char* espeak;  // as given to espeak-ng
  int rate;
};
constexpr Voice kVoices[] = {{"en-us+f2", "en-us+f2", 150},
                             {"en-us+f3", "en-us+f3", 160},
                             {"en-us+f4", "en-us+f4", 165},
                             {"en-gb+f2", "en-gb+f2", 150}};

struct Condition {
  const char* name;
  test::RecordingConditions conditions;
};
const Condition kConditions[] = {
    {"clean", {}},
    {"20 dB noise + echo", {.snr_db = 20.0f, .echo = true}},
    {"8000 Hz", {.sample_rate = 8000}},
};

enum Mode {
  kRhubarb,
  kRhubarbDialog,
  kRhubarbPhonetic,
  kFaciesTranscript,
  kFaciesWords,
  kFaciesWordsDialog,
  kFaciesPhonetic,
  kRhubarbDialogWrong,
  kFaciesWordsDialogWrong,
  kModes
};
constexpr const char* kModeNames[kModes] = {
    "rhubarb",           "rhubarb -d dialog",    "rhubarb phonetic",
    "facies transcript", "facies words",         "facies words+dialog",
    "facies phonetic",   "rhubarb -d 20% wrong", "facies words+dialog 20% wrong",
};
bool IsRhubarb(int mode) {
  return mode == kRhubarb || mode == kRhubarbDialog || mode == kRhubarbPhonetic ||
         mode == kRhubarbDialogWrong;
}

// One mode's results over some recordings.
struct Tally {
  test::LipSyncScore score;  // facies: bilabials and open vowels by the rig's lips
  test::LipSyncScore cues;   // everyone: bilabials and open vowels by the mouth cues
  double seconds = 0.0;      // wall
  int runs = 0, failures = 0;
  void Add(const test::LipSyncScore& s, const test::LipSyncScore& c, double t) {
    score.Add(s), cues.Add(c), seconds += t, ++runs;
  }
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text << "\n";
}

// Runs the program with the arguments (no shell), its stdout and stderr to `log`; the exit
// status, or -1 when it could not run.
int RunProgram(const std::vector<std::string>& args, const fs::path& log) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) dup2(fileno(f), 1), dup2(fileno(f), 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Ratio(int right, int all) {
  char s[48];
  if (all == 0) return "   -";
  std::snprintf(s, sizeof s, "%.3f (%d/%d)", double(right) / all, right, all);
  return s;
}

void PrintTable(const std::string& title, const std::vector<Tally>& tallies, double audio_seconds,
                bool with_rhubarb) {
  std::printf("\n%s\n", title.c_str());
  std::printf("  %-30s %6s  %-18s %-18s %8s  %-18s %-18s %8s %7s\n", "mode", "frames", "bilabials",
              "open vowels", "silences", "bilabials (cues)", "open (cues)", "wall s", "x real");
  for (int m = 0; m < kModes; ++m) {
    if (m == kRhubarbDialogWrong) std::printf("  -- dialog 20%% wrong (every 5th word replaced)\n");
    if (IsRhubarb(m) && !with_rhubarb) continue;
    const Tally& t = tallies[m];
    if (t.runs == 0) continue;
    const test::LipSyncScore& s = t.score;
    std::printf("  %-30s %6.3f  %-18s %-18s %8.3f  %-18s %-18s %8.1f %7.3f", kModeNames[m],
                s.FrameAccuracy(), Ratio(s.bilabials_sealed, s.bilabials).c_str(),
                Ratio(s.open_vowels_open, s.open_vowels).c_str(), s.Silences(),
                Ratio(t.cues.bilabials_sealed, t.cues.bilabials).c_str(),
                Ratio(t.cues.open_vowels_open, t.cues.open_vowels).c_str(), t.seconds,
                audio_seconds > 0 ? t.seconds / audio_seconds : 0.0);
    if (t.failures) std::printf("  (%d failed)", t.failures);
    std::printf("\n");
  }
}

int Main(int argc, char** argv) {
  constexpr int kAll = static_cast<int>(std::size(kSentences));
  int sentences = kDefaultSentences, limit = 1 << 30;
  bool keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--sentences" && i + 1 < argc) {
      sentences = std::clamp(std::atoi(argv[++i]), 1, kAll);
    } else if (arg == "--recordings" && i + 1 < argc) {
      limit = std::max(std::atoi(argv[++i]), 1);
    } else if (arg == "--keep") {
      keep = true;
    } else {
      std::fprintf(stderr,
                   "usage: FACIES_RHUBARB=path %s [--sentences N] [--recordings N] [--keep]\n",
                   argv[0]);
      return 2;
    }
  }
  const char* rhubarb_env = std::getenv("FACIES_RHUBARB");
  const std::string rhubarb = rhubarb_env ? rhubarb_env : "";
  const bool with_rhubarb = !rhubarb.empty() && access(rhubarb.c_str(), X_OK) == 0;

  char dir_template[] = "/tmp/facies_lipsync_XXXXXX";
  if (!mkdtemp(dir_template)) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path dir = dir_template;
  struct RemoveAtExit {  // the temporary folder goes also when something throws
    fs::path dir;
    bool keep;
    ~RemoveAtExit() {
      std::error_code ec;
      if (!keep) fs::remove_all(dir, ec);
    }
  } remove_at_exit{dir, keep};

  std::printf(
      "Lip-sync from a recording: facies against Rhubarb Lip Sync, %zu voices x %zu conditions x "
      "%d of the %d sentences each (rotated: each condition and each voice sees different "
      "ones)\n",
      std::size(kVoices), std::size(kConditions), sentences, kAll);
  if (with_rhubarb) {
    const fs::path log = dir / "version.txt";
    RunProgram({rhubarb, "--version"}, log);
    std::string version = ReadFile(log);
    while (!version.empty() && std::isspace(static_cast<unsigned char>(version.back())))
      version.pop_back();
    version.erase(0, version.find_first_not_of(" \n\r\t"));
    std::printf("Rhubarb: %s (%s), --threads 1, extended shapes (GHX).\n", rhubarb.c_str(),
                version.c_str());
    std::printf(
        "  Note: this Rhubarb build uses PocketSphinx's older semi-continuous en-us (PTM) "
        "acoustic model, not the cmusphinx-en-us-5.2 model of the official 1.14 release (the "
        "source snapshot lacked those files); its recognition and speed may differ from an "
        "official binary.\n"
        "  Rhubarb refuses input below 16 kHz: its 8000 Hz recordings are given upsampled to "
        "16 kHz (the same 4 kHz band); facies gets them at 8000 Hz.\n");
  } else {
    std::printf("Rhubarb was not found (set FACIES_RHUBARB to its binary%s): facies only.\n",
                rhubarb.empty() ? "" : "; the path given is not executable");
  }
  std::printf(
      "Scores (tests/support/lipsync_eval.h): frames = 10 ms frames with the true shape class; "
      "bilabials = p/b/m sealed within 40 ms of the centre; open vowels = mouth open (C/D) at "
      "aa-viseme vowels; silences = pauses >= 0.2 s at rest (X).\n"
      "  facies' bilabials/open vowels are by the rig's inner lips (ScoreAnimation); the "
      "'(cues)' columns score everyone's mouth cues the same way (ScoreCues; for Rhubarb the "
      "two are the same). Wall seconds include loading models per recording for both tools "
      "(one Speak() call / one rhubarb process each).\n");

  SpeakOptions options;
  options.life = LifeOptions::Still();
  const Rig& rig = test::DefaultRig();

  std::map<std::string, std::vector<Tally>> by_voice, by_condition;
  std::vector<Tally> overall(kModes);
  std::map<std::string, double> voice_audio, condition_audio;
  double audio_total = 0.0;
  int recordings = 0, dialog_changed = 0, dialog_wrong_changed = 0;
  const Clock::time_point run_start = Clock::now();

  for (const Voice& v : kVoices) {
    char voice_name[64];
    std::snprintf(voice_name, sizeof voice_name, "%s rate %d", v.name, v.rate);
    by_voice[voice_name].resize(kModes);
    for (const Condition& c : kConditions) {
      by_condition[c.name].resize(kModes);
      for (int i = 0; i < sentences && recordings < limit; ++i) {
        // Voice v, condition c: sentences k(v + c) .. k(v + c) + k - 1 (mod 8), so that with
        // k = 2 each condition has all eight and each voice six different ones.
        const int sentence = (sentences * int((&v - kVoices) + (&c - kConditions)) + i) % kAll;
        const std::string text = kSentences[sentence];
        const std::string wrong = test::TwentyPercentWrong(text);
        SynthesisOptions voice;
        voice.voice = v.espeak, voice.rate = v.rate;
        const uint64_t seed = 1000 * (&v - kVoices) + 100 * (&c - kConditions) + sentence + 1;
        const test::TimedRecording r = test::MakeRecording(text, voice, c.conditions, seed);
        const double duration = r.audio.Duration();
        ++recordings;
        audio_total += duration, voice_audio[voice_name] += duration,
            condition_audio[c.name] += duration;
        std::fprintf(
            stderr, "[%d/%zu] %s, %s: \"%s\" (%.2f s)\n", recordings,
            std::min<size_t>(limit, std::size(kVoices) * std::size(kConditions) * sentences),
            voice_name, c.name, text.c_str(), duration);

        auto record = [&](int mode, const test::LipSyncScore& s, const test::LipSyncScore& cues,
                          double seconds) {
          overall[mode].Add(s, cues, seconds);
          by_voice[voice_name][mode].Add(s, cues, seconds);
          by_condition[c.name][mode].Add(s, cues, seconds);
        };
        auto fail = [&](int mode, const std::string& why) {
          ++overall[mode].failures, ++by_voice[voice_name][mode].failures,
              ++by_condition[c.name][mode].failures;
          std::fprintf(stderr, "  %s failed: %s\n", kModeNames[mode], why.c_str());
        };

        if (with_rhubarb) {
          const fs::path wav = dir / "in.wav";
          // Rhubarb refuses input below 16 kHz ("Upsampling not supported"): a narrower band
          // is given to it upsampled, its content unchanged.
          WriteWav(r.audio.sample_rate < 16000 ? Resample(r.audio, 16000) : r.audio, wav);
          WriteFile(dir / "dialog.txt", text);
          WriteFile(dir / "wrong.txt", wrong);
          auto run_rhubarb = [&](int mode, std::vector<std::string> extra) {
            const fs::path out = dir / "out.tsv";
            fs::remove(out);
            std::vector<std::string> args = {rhubarb, "-q", "-f", "tsv", "--threads", "1"};
            args.insert(args.end(), extra.begin(), extra.end());
            args.insert(args.end(), {wav.string(), "-o", out.string()});
            const Clock::time_point start = Clock::now();
            const int rc = RunProgram(args, dir / "rhubarb.log");
            const double seconds = Since(start);
            if (rc != 0)
              return fail(mode,
                          "exit " + std::to_string(rc) + ": " + ReadFile(dir / "rhubarb.log"));
            try {
              const std::vector<MouthCue> cues = test::ParseCuesTsv(ReadFile(out));
              const test::LipSyncScore s = test::ScoreCues(cues, r.truth, duration);
              record(mode, s, s, seconds);
            } catch (const Error& e) {
              fail(mode, e.what());
            }
          };
          run_rhubarb(kRhubarb, {});
          run_rhubarb(kRhubarbDialog, {"-d", (dir / "dialog.txt").string()});
          run_rhubarb(kRhubarbPhonetic, {"--recognizer", "phonetic"});
          run_rhubarb(kRhubarbDialogWrong, {"-d", (dir / "wrong.txt").string()});
        }

        auto run_facies = [&](int mode, auto speak) {
          try {
            const Clock::time_point start = Clock::now();
            const SpokenAnimation spoken = speak();
            const double seconds = Since(start);
            record(mode, test::ScoreAnimation(spoken, r.truth, rig),
                   test::ScoreCues(test::CuesOf(spoken), r.truth, duration), seconds);
            return spoken.recognition;
          } catch (const Error& e) {
            fail(mode, e.what());
            return std::optional<Recognition>();
          }
        };
        auto said = [](const std::optional<Recognition>& rec) {
          std::string s;
          if (rec) {
            for (const auto& w : rec->words)
              if (w.label != "SIL") s += w.label + " ";
          }
          return s;
        };
        run_facies(kFaciesTranscript, [&] { return Speak(text, r.audio, rig, options); });
        const auto heard = run_facies(kFaciesWords, [&] { return Speak(r.audio, rig, options); });
        SpeakOptions dialog = options;
        dialog.recognizer.dialog = text;
        const auto heard_dialog =
            run_facies(kFaciesWordsDialog, [&] { return Speak(r.audio, rig, dialog); });
        SpeakOptions dialog_wrong = options;
        dialog_wrong.recognizer.dialog = wrong;
        const auto heard_wrong =
            run_facies(kFaciesWordsDialogWrong, [&] { return Speak(r.audio, rig, dialog_wrong); });
        SpeakOptions phonetic = options;
        phonetic.recognizer.mode = RecognizerMode::kPhonetic;
        run_facies(kFaciesPhonetic, [&] { return Speak(r.audio, rig, phonetic); });
        dialog_changed += said(heard) != said(heard_dialog);
        dialog_wrong_changed += said(heard) != said(heard_wrong);
        std::fprintf(stderr, "  facies heard \"%s\"; with dialog \"%s\"\n", said(heard).c_str(),
                     said(heard_dialog).c_str());
      }
    }
  }

  std::printf(
      "\n%d recordings, %.1f s of audio; the dialog hint changed facies' recognised words "
      "on %d of them (20%% wrong: %d)%s.\n",
      recordings, audio_total, dialog_changed, dialog_wrong_changed,
      dialog_changed == 0 ? " -- RecognizerOptions::dialog appears unused so far" : "");
  std::printf("20%% wrong dialog example: \"%s\"\n",
              test::TwentyPercentWrong(kSentences[0]).c_str());
  for (const Voice& v : kVoices) {
    const std::string name = std::string(v.name) + " rate " + std::to_string(v.rate);
    const std::vector<Tally>& t = by_voice[name];
    PrintTable("voice " + name + " (" + std::to_string(t[kFaciesTranscript].runs) +
                   " recordings, all conditions)",
               t, voice_audio[name], with_rhubarb);
  }
  for (const Condition& c : kConditions) {
    const std::vector<Tally>& t = by_condition[c.name];
    PrintTable("condition " + std::string(c.name) + " (" +
                   std::to_string(t[kFaciesTranscript].runs) + " recordings, all voices)",
               t, condition_audio[c.name], with_rhubarb);
  }
  PrintTable("OVERALL (" + std::to_string(recordings) + " recordings)", overall, audio_total,
             with_rhubarb);
  std::printf("\nrun took %.1f s wall (x real = wall seconds per second of audio)\n",
              Since(run_start));
  if (keep) std::printf("files kept in %s\n", dir.c_str());
  return 0;
}

}  // namespace
}  // namespace facies

int main(int argc, char** argv) {
  try {
    return facies::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lipsync_compare: %s\n", e.what());
    return 1;
  }
}
