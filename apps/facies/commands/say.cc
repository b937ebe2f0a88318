// facies say "TEXT" -o hello.mp4 | --audio voice.wav --text "transcript" | --batch lines.tsv -o
// dir/: text (or a recording and its transcript) -> phonemes -> visemes -> muscle motion ->
// video with the voice, GLB (ARKit morph targets) + WAV, JSON timeline, ARKit CSV or Rhubarb
// mouth cues.
#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <thread>

#include "commands/commands.h"
#include "commands/common.h"
#include "commands/progress.h"
#include "commands/rig_common.h"
#include "commands/video_job.h"
#include "facies/anim/animation_export.h"
#include "facies/anim/arkit_retarget.h"
#include "facies/anim/procedural.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/rig/expressions.h"
#include "facies/speech/alignment.h"
#include "facies/speech/coarticulation.h"
#include "facies/speech/dialogue_table.h"
#include "facies/speech/mouth_cues.h"
#include "facies/speech/synthesizer.h"

namespace facies::cli {
namespace {

struct SayOptions {
  std::string text_argument, text, audio, batch, output, format;
  std::string voice = "en-us";
  int rate = 175, pitch = 50;
  bool ssml = false;
  std::vector<std::string> emotions;
  std::string mesh, rig;
  std::string camera = "portrait", shading = "phong", size = "1280x720";
  double fps = 30.0;
  bool still = false;
  bool basic_shapes = false;
  int jobs = 0;
};

enum class Format { kMp4, kGlb, kTimeline, kCsv, kRhubarbTsv, kRhubarbJson, kWav };

Format FormatOf(const SayOptions& o, const std::string& output) {
  if (!o.format.empty()) {
    static const std::vector<std::pair<std::string, Format>> kNames = {
        {"mp4", Format::kMp4},
        {"glb", Format::kGlb},
        {"gltf", Format::kGlb},
        {"json", Format::kTimeline},
        {"csv", Format::kCsv},
        {"tsv", Format::kRhubarbTsv},
        {"rhubarb", Format::kRhubarbTsv},
        {"rhubarb-json", Format::kRhubarbJson},
        {"wav", Format::kWav}};
    for (const auto& [name, format] : kNames) {
      if (name == o.format) return format;
    }
    throw Error("--format: unknown '" + o.format +
                "' (expected mp4, glb, gltf, json, csv, tsv, rhubarb-json or wav)");
  }
  const std::string extension = std::filesystem::path(output).extension().string();
  if (extension == ".mp4") return Format::kMp4;
  if (IsGltfPath(output)) return Format::kGlb;
  if (extension == ".json") return Format::kTimeline;
  if (extension == ".csv") return Format::kCsv;
  if (extension == ".tsv") return Format::kRhubarbTsv;
  if (extension == ".wav") return Format::kWav;
  throw Error(output + ": unknown output format '" + extension +
              "' (expected .mp4, .glb, .gltf, .json, .csv, .tsv or .wav; or --format)");
}

std::string ExtensionOf(Format format) {
  switch (format) {
    case Format::kMp4:
      return ".mp4";
    case Format::kGlb:
      return ".glb";
    case Format::kTimeline:
      return ".json";
    case Format::kCsv:
      return ".csv";
    case Format::kRhubarbTsv:
      return ".tsv";
    case Format::kRhubarbJson:
      return ".json";
    case Format::kWav:
      return ".wav";
  }
  return ".mp4";
}

// What one line becomes: the utterance, its visemes and the whole timeline.
struct Spoken {
  Utterance utterance;
  VisemeSequence visemes;
  Timeline timeline;
  std::vector<std::string> notes;
};

Spoken Speak(const SayOptions& o, const std::string& text, const Rig& rig) {
  SynthesisOptions synthesis;
  synthesis.voice = o.voice;
  synthesis.rate = o.rate;
  synthesis.pitch = o.pitch;
  synthesis.ssml = o.ssml;
  Spoken out;
  out.utterance = Synthesize(text, synthesis);
  if (!o.audio.empty()) {
    const Audio recording = ReadAudio(o.audio);
    AlignmentSummary summary;
    out.utterance = AlignUtterance(out.utterance, recording, {}, &summary);
    char line[160];
    std::snprintf(line, sizeof line,
                  "aligned the transcript's %.2f s of synthetic speech to the %.2f s recording "
                  "(%d path steps, %.0f ms)",
                  summary.reference_duration, summary.recording_duration, summary.path_length,
                  summary.seconds * 1000);
    out.notes.push_back(line);
    for (const std::string& warning : summary.warnings) out.notes.push_back("warning: " + warning);
  }
  out.visemes = ToVisemes(out.utterance.phonemes);
  for (const std::string& unknown : out.visemes.unknown) {
    out.notes.push_back("phoneme '" + unknown + "' is not in the viseme table; shown as a " +
                        "neutral shape");
  }
  Timeline speech = SpeechTimeline(out.utterance, out.visemes, rig);
  Timeline& timeline = out.timeline;
  timeline.duration = speech.duration;
  timeline.fps = o.fps;
  // Below the speech: the expression the line is said with, and the life of a face.
  if (!o.emotions.empty()) {
    Layer layer{"expression", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    for (const auto& [name, value] : ParseAssignments(o.emotions, "--emotion")) {
      EmotionFromString(name);  // a clear error for a wrong name
      layer.tracks.push_back({"emotion:" + name, {MakeKey(0.0, value)}});
    }
    timeline.layers.push_back(std::move(layer));
  }
  if (!o.still) {
    Layer life{"life", LayerMode::kAdditive, 1.0f, {}, {}, {}};
    life.tracks.push_back(MakeBlinkTrack(timeline.duration, {}));
    for (Track& track : MakeSaccadeTracks(timeline.duration, {})) life.tracks.push_back(track);
    for (Track& track : MakeIdleHeadTracks(timeline.duration, {})) life.tracks.push_back(track);
    timeline.layers.push_back(std::move(life));
  }
  timeline.layers.push_back(std::move(speech.layers.front()));
  return out;
}

RenderOptions RenderOptionsOf(const SayOptions& o) {
  RenderOptions options;
  options.camera = CameraPresetFromString(o.camera);
  options.shading = ShadingFromString(o.shading);
  ParseSize(o.size, &options);
  return options;
}

// Writes one line's outputs; returns a description for the report.
std::string Write(const SayOptions& o, const Spoken& spoken, const Rig& rig, Format format,
                  const std::filesystem::path& output, Renderer* renderer, bool progress) {
  const Utterance& u = spoken.utterance;
  char text[256];
  switch (format) {
    case Format::kMp4: {
      // The sound track: the user's recording as it is, or the synthetic voice in a
      // temporary WAV (removed afterwards).
      std::unique_ptr<TemporaryWav> voice;
      if (o.audio.empty()) voice = std::make_unique<TemporaryWav>(u.audio);
      VideoOptions video;
      video.fps = o.fps;
      video.audio = voice ? voice->path() : std::filesystem::path(o.audio);
      const RenderOptions options = RenderOptionsOf(o);
      const int frames = RenderTimelineVideo(spoken.timeline, rig, nullptr, options, video, output,
                                             renderer, progress);
      std::snprintf(text, sizeof text, "%d frames, %dx%d at %g fps, %.2f s of speech", frames,
                    options.width, options.height, o.fps, u.Duration());
      return text;
    }
    case Format::kGlb: {
      const Timeline arkit = RetargetToArkit(spoken.timeline, rig, o.fps);
      const GltfScene scene = MakeArkitAnimation(rig, arkit, o.fps);
      std::filesystem::path wav = output;
      wav.replace_extension(".wav");
      WriteWav(u.audio, wav);
      WriteGltf(scene, output);
      std::snprintf(text, sizeof text, "%zu ARKit morph targets, %.2f s at %g fps; voice in %s",
                    scene.mesh.morph_targets.size(), u.Duration(), o.fps, wav.c_str());
      return text;
    }
    case Format::kTimeline:
      WriteTimeline(spoken.timeline, output);
      std::snprintf(text, sizeof text, "timeline, %zu layers, %.2f s",
                    spoken.timeline.layers.size(), u.Duration());
      return text;
    case Format::kCsv: {
      const Timeline arkit = RetargetToArkit(spoken.timeline, rig, o.fps);
      const auto frames = SampleArkitWeights(arkit, o.fps);
      WriteFileAtomically(output, ArkitCsvToString(frames, o.fps));
      std::snprintf(text, sizeof text, "ARKit CSV, %zu frames at %g fps", frames.size(), o.fps);
      return text;
    }
    case Format::kRhubarbTsv:
    case Format::kRhubarbJson: {
      MouthCueOptions cue_options;
      cue_options.extended = !o.basic_shapes;
      const auto cues = MouthCues(spoken.visemes, u.phonemes, u.Duration(), cue_options);
      const std::string sound = o.audio.empty() ? "" : std::filesystem::path(o.audio).string();
      WriteFileAtomically(output, format == Format::kRhubarbTsv
                                      ? MouthCuesTsv(cues, u.Duration())
                                      : MouthCuesJson(cues, u.Duration(), sound));
      std::snprintf(text, sizeof text, "%zu Rhubarb mouth cues, %.2f s", cues.size(), u.Duration());
      return text;
    }
    case Format::kWav:
      WriteWav(u.audio, output);
      std::snprintf(text, sizeof text, "%.2f s at %d Hz", u.Duration(), u.audio.sample_rate);
      return text;
  }
  return "";
}

void RunBatch(const SayOptions& o, const Rig& rig) {
  if (!o.audio.empty()) throw Error("--batch: takes text only, not --audio");
  const std::vector<DialogueLine> lines = ReadDialogueTable(o.batch);
  const Format format = o.format.empty() ? Format::kMp4 : FormatOf(o, "");
  // The folder must be there (docs/cli.md): creating one from a typo would scatter outputs.
  std::error_code error;
  const auto status = std::filesystem::status(o.output, error);
  if (!std::filesystem::exists(status)) {
    throw Error("--batch: the output folder '" + Excerpt(o.output) +
                "' does not exist (create it first)");
  }
  if (!std::filesystem::is_directory(status)) {
    throw Error("--batch: -o '" + Excerpt(o.output) + "' is not a folder (expected the folder " +
                "the lines are written into)");
  }
  std::vector<size_t> todo;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!std::filesystem::exists(
            std::filesystem::path(o.output) / (lines[i].id + ExtensionOf(format)), error))
      todo.push_back(i);
  }
  const size_t skipped = lines.size() - todo.size();
  const int jobs = std::max(
      1, std::min<int>(o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()),
                       static_cast<int>(todo.size())));
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::vector<std::string> failures;
  int done = 0;
  Progress progress("say", static_cast<int>(todo.size()), "lines");
  auto work = [&] {
    std::unique_ptr<Renderer> renderer;
    for (size_t k = next++; k < todo.size(); k = next++) {
      const DialogueLine& line = lines[todo[k]];
      try {
        if (format == Format::kMp4 && !renderer) renderer = std::make_unique<Renderer>();
        const Spoken spoken = Speak(o, line.text, rig);
        Write(o, spoken, rig, format,
              std::filesystem::path(o.output) / (line.id + ExtensionOf(format)), renderer.get(),
              false);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(mutex);
        failures.push_back(line.id + ": " + e.what());
      }
      const std::lock_guard<std::mutex> lock(mutex);
      progress.Update(++done);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  std::printf("wrote %zu of %zu lines into %s (%zu already there, %zu failed; %d jobs)\n",
              todo.size() - failures.size(), lines.size(), o.output.c_str(), skipped,
              failures.size(), jobs);
  for (const std::string& failure : failures)
    std::fprintf(stderr, "facies: error: %s\n", failure.c_str());
  if (!failures.empty()) throw Error(std::to_string(failures.size()) + " of the lines failed");
}

void RunSay(const SayOptions& o) {
  if (!o.text.empty() && !o.text_argument.empty())
    throw Error("give the text once: as the argument or as --text, not both");
  const std::string text = o.text.empty() ? o.text_argument : o.text;
  if (!o.batch.empty()) {
    if (!text.empty()) throw Error("--batch: the lines come from the file; give no text");
    CheckNotAnInput(o.output, {o.batch, o.mesh, o.rig});
    RunBatch(o, LoadRig(o.mesh, o.rig));
    return;
  }
  if (!o.audio.empty() && text.empty()) {
    throw Error("--audio " + o.audio +
                ": a recording needs its transcript (--text \"what is said\"): facies times the "
                "transcript's phonemes on the recording; it does not recognise speech");
  }
  if (text.empty())
    throw Error("nothing to say: give the text (facies say \"Hello.\" -o hello.mp4)");
  const Format format = FormatOf(o, o.output);
  CheckNotAnInput(o.output, {o.audio, o.mesh, o.rig});
  CheckOutputFolder(o.output);
  if (format == Format::kGlb) {
    std::filesystem::path wav = o.output;
    CheckNotAnInput(wav.replace_extension(".wav"), {o.audio});
  }
  // Fail early on what does not need the speech: the output's folder, the render options.
  if (format == Format::kMp4) RenderOptionsOf(o);
  const Rig rig = LoadRig(o.mesh, o.rig);
  std::unique_ptr<Renderer> renderer;
  if (format == Format::kMp4) renderer = std::make_unique<Renderer>();
  const Spoken spoken = Speak(o, text, rig);
  PrintNotes(spoken.notes);
  const std::string what = Write(o, spoken, rig, format, o.output, renderer.get(), true);
  std::printf("wrote %s (%s)\n", o.output.c_str(), what.c_str());
}

}  // namespace

void AddSayCommand(CLI::App& app) {
  auto o = std::make_shared<SayOptions>();
  CLI::App* command = app.add_subcommand(
      "say", "Speak a sentence: the talking head as video with the voice, or the animation");
  command->add_option("text", o->text_argument, "What to say (UTF-8)");
  command->add_option("--text", o->text, "What to say; with --audio, the recording's transcript");
  command->add_option("--audio", o->audio,
                      "A recording (WAV, FLAC, OGG) of the text: its timing and sound are used");
  command->add_option("--batch", o->batch,
                      "A dialogue table: one 'id<TAB>text' per line; -o names the folder");
  command->add_option("--voice", o->voice, "espeak-ng voice (see 'facies voices')")
      ->capture_default_str();
  command->add_option("--rate", o->rate, "Words per minute (80-450)")
      ->check(WholeNumber(80, 450))
      ->capture_default_str();
  command->add_option("--pitch", o->pitch, "Base pitch (0-100)")
      ->check(WholeNumber(0, 100))
      ->capture_default_str();
  command->add_flag("--ssml", o->ssml, "The text is SSML");
  command->add_option("--emotion", o->emotions, "Say it with an expression: happiness=0.5")
      ->delimiter(',');
  command->add_flag("--still", o->still, "No blinks, gaze shifts or head sway");
  command->add_option("--mesh", o->mesh, "The head (default: the built-in head)");
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  command->add_option("--camera", o->camera, "Video camera preset")->capture_default_str();
  command->add_option("--shading", o->shading, "flat, gouraud or phong")->capture_default_str();
  command->add_option("--size", o->size, "Video WIDTHxHEIGHT")->capture_default_str();
  command->add_option("--fps", o->fps, "Frames per second")
      ->check(FiniteNumber(1.0, 240.0))
      ->capture_default_str();
  command->add_flag("--basic-shapes", o->basic_shapes,
                    "Rhubarb cues with shapes A-F only (no G, H, X)");
  command->add_option("--format", o->format,
                      "mp4, glb, gltf, json (timeline), csv (ARKit), tsv or rhubarb-json "
                      "(mouth cues), wav; default: by the output's extension (batch: mp4)");
  command->add_option("-j,--jobs", o->jobs, "Batch: lines at once (default: all cores)")
      ->check(WholeNumber(1, limits::kMaxThreads));
  command->add_option("-o,--output", o->output, "Output file (batch: folder)")->required();
  command->callback([o] { RunSay(*o); });
}

}  // namespace facies::cli
