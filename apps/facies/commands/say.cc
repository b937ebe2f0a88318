// facies say "TEXT" -o hello.mp4 | --audio voice.wav [--text "transcript"] | --batch lines.tsv
// -o dir/: text (or a recording, with its transcript or recognised) -> phonemes -> visemes ->
// muscle motion -> video with the voice, GLB (ARKit morph targets) + WAV, JSON timeline, ARKit
// CSV or Rhubarb mouth cues.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/progress.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/render/video_writer.h"
#include "facies/speech/audio.h"
#include "facies/speech/dialogue_table.h"
#include "facies/speech/speak.h"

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
  std::string backend = "auto";
  double fps = 30.0;
  bool still = false;
  bool basic_shapes = false;
  std::string targets;
  bool quantize = false;
  int jobs = 0;
  std::string recognizer = "words";
  std::string dialog;
  double min_confidence = 0.0;
  bool hints = false;
  PhysicsFlags physics;
};

SpeakOptions SpeakOptionsOf(const SayOptions& o) {
  SpeakOptions options;
  options.synthesis.voice = o.voice;
  options.synthesis.rate = o.rate;
  options.synthesis.pitch = o.pitch;
  options.synthesis.ssml = o.ssml;
  options.emotions = ParseAssignments(o.emotions, "--emotion");
  if (o.still) options.life = LifeOptions::Still();
  options.fps = o.fps;
  options.recognizer.mode =
      o.recognizer == "phonetic" ? RecognizerMode::kPhonetic : RecognizerMode::kWords;
  options.min_word_confidence = o.min_confidence;
  return options;
}

RenderOptions RenderOptionsOf(const SayOptions& o) {
  RenderOptions options;
  options.camera = CameraPresetFromString(o.camera);
  options.shading = ShadingFromString(o.shading);
  ParseSize(o.size, &options);
  return options;
}

AnimationWriteOptions WriteOptionsOf(const SayOptions& o, const std::string& format) {
  AnimationWriteOptions options;
  options.format = format;
  options.fps = o.fps;
  options.targets = "arkit";  // engines take ARKit's 52 shapes
  ParseTargets(o.targets, &options);
  options.quantize = o.quantize;
  options.extended_mouth_shapes = !o.basic_shapes;
  return options;
}

// The text said, or the recording timed by its transcript (or dialog hint) or recognised, as
// an animation. `recognizer` is loaded on first use (the models take a second or two).
// The line said; its notes (a dialog's words the dictionary lacks, ...) printed, or with
// `notes_of_batch` kept there (a batch prints them after its lines, each with its line's id).
Animation Said(const SayOptions& o, const std::string& text, const std::string& recording,
               bool text_is_hint, std::unique_ptr<Recognizer>* recognizer, const Rig& rig,
               std::vector<std::string>* notes_of_batch) {
  const bool notes = notes_of_batch == nullptr;
  const SpeakOptions options = SpeakOptionsOf(o);
  SpokenAnimation spoken;
  if (recording.empty()) {
    spoken = Speak(text, rig, options);
  } else if (!text.empty() && !text_is_hint) {
    spoken = Speak(text, ReadAudio(recording), rig, options);
  } else {
    const Audio audio = ReadAudio(recording);
    if (!*recognizer) {
      RecognizerOptions recognizer_options = options.recognizer;
      // A long recording (a minute or more) shows its progress; a batch shows its lines'.
      if (notes && audio.Duration() >= 60.0) {
        auto progress = std::make_shared<Progress>(
            "recognise", static_cast<int>(std::ceil(audio.Duration())), "s");
        recognizer_options.progress = [progress](double done, double) {
          progress->Update(static_cast<int>(std::ceil(done)));
        };
      }
      *recognizer = std::make_unique<Recognizer>(recognizer_options);
    }
    spoken = Speak(audio, **recognizer, rig, options, text);
  }
  if (notes) {
    PrintNotes(spoken.notes);
  } else {
    *notes_of_batch = spoken.notes;
  }
  return spoken.ToAnimation(recording);
}

// How a batch shares the cores: `jobs` lines at once (default: one per core), each rendered
// with `render_threads` (the CPU rasterizer's; cores / jobs) and encoded by x264 with
// `encoder_threads`. A line's synthesis and posing are serial work beside its rendering, so a
// line per core with one thread each beats fewer lines with more threads, and neither
// oversubscribes the cores (docs/performance.md, "Video encoding": measured on 2 cores).
struct BatchPool {
  int jobs = 1;
  int render_threads = 1;
  int encoder_threads = 1;
};

BatchPool BatchPoolFor(int requested_jobs, int lines, bool simulated) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  BatchPool pool;
  pool.jobs = simulated ? 1 : requested_jobs > 0 ? requested_jobs : cores;
  pool.jobs = std::max(1, std::min(pool.jobs, lines));
  // The cores left to each line's renderer and encoder once the lines share them.
  const int share = std::max(1, cores / pool.jobs);
  pool.render_threads = share;
  pool.encoder_threads = std::max(1, std::min(share, 4));
  return pool;
}

std::unique_ptr<Renderer> MakeBatchRenderer(const SayOptions& o, const BatchPool& pool) {
  return std::make_unique<Renderer>(RenderBackendFromString(o.backend), pool.render_threads);
}

void RunBatch(const SayOptions& o, const Rig& rig) {
  if (!o.audio.empty())
    throw Error(
        "--batch: the recordings are named in the table (id<TAB>text<TAB>recording), "
        "not by --audio");
  const std::vector<DialogueLine> lines = ReadDialogueTable(o.batch);
  const AnimationFormats formats = CliAnimationFormats();
  const AnimationFormat& format = formats.Named(o.format.empty() ? "mp4" : o.format);
  const std::string extension = format.extensions.front();
  const RenderOptions render = RenderOptionsOf(o);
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
  // No line's output may be a recording the table names (a wav batch into the recordings'
  // folder would overwrite them).
  std::set<std::filesystem::path> recordings;
  for (const DialogueLine& line : lines) {
    if (!line.recording.empty())
      recordings.insert(std::filesystem::weakly_canonical(line.recording, error));
  }
  for (const DialogueLine& line : lines) {
    // The line's file, and the synthetic voice written beside it (hello.glb and hello.wav).
    for (const std::string& name : {line.id + extension, line.id + ".wav"}) {
      const std::filesystem::path out = std::filesystem::path(o.output) / name;
      if (recordings.count(std::filesystem::weakly_canonical(out, error)) != 0)
        throw Error("--batch: line '" + line.id + "' would write " + out.string() +
                    ", a recording the table names (write into another folder)");
    }
  }
  std::vector<size_t> todo;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!std::filesystem::exists(std::filesystem::path(o.output) / (lines[i].id + extension),
                                 error))
      todo.push_back(i);
  }
  const size_t skipped = lines.size() - todo.size();
  // One tissue simulation steps one sequence at a time (physics/tissue_stage.h).
  const bool simulated = !rig.skin_stages().empty();
  const BatchPool pool = BatchPoolFor(o.jobs, static_cast<int>(todo.size()), simulated);
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::vector<std::pair<size_t, std::string>> failures, notes;  // (line, message)
  int done = 0;
  Progress progress("say", static_cast<int>(todo.size()), "lines");
  // Each worker encodes with few x264 threads: the lines' encoders run beside each other.
  VideoOptions video;
  video.encoder_threads = pool.encoder_threads;
  auto work = [&] {
    // Each thread its own renderer (one GL context per thread) and so its own table.
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<Recognizer> recognizer;
    AnimationFormats mine;
    for (size_t k = next++; k < todo.size(); k = next++) {
      const DialogueLine& line = lines[todo[k]];
      try {
        if (!renderer && format.name() == "mp4") renderer = MakeBatchRenderer(o, pool);
        if (mine.all().empty()) mine = CliAnimationFormats(render, renderer.get(), video);
        std::vector<std::string> line_notes;
        const Animation said =
            Said(o, line.text, line.recording.string(), o.hints, &recognizer, rig, &line_notes);
        {
          const std::lock_guard<std::mutex> lock(mutex);
          for (const std::string& note : line_notes)
            notes.emplace_back(todo[k], line.id + ": " + note);
        }
        WriteAnimation(said, rig, std::filesystem::path(o.output) / (line.id + extension),
                       WriteOptionsOf(o, format.name()), mine);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(mutex);
        failures.emplace_back(todo[k], line.id + ": " + e.what());
      }
      const std::lock_guard<std::mutex> lock(mutex);
      progress.Update(++done);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < pool.jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
  // In the table's order, however they finished.
  std::stable_sort(notes.begin(), notes.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [line, note] : notes) std::fprintf(stderr, "facies: note: %s\n", note.c_str());
  std::sort(failures.begin(), failures.end());
  std::printf("wrote %zu of %zu lines into %s (%zu already there, %zu failed; %d jobs)\n",
              todo.size() - failures.size(), lines.size(), o.output.c_str(), skipped,
              failures.size(), pool.jobs);
  for (const auto& [line, failure] : failures)
    std::fprintf(stderr, "facies: error: %s\n", failure.c_str());
  if (!failures.empty()) throw Error(std::to_string(failures.size()) + " of the lines failed");
}

void RunSay(const SayOptions& o) {
  if (!o.text.empty() && !o.text_argument.empty())
    throw Error("give the text once: as the argument or as --text, not both");
  const std::string text = o.text.empty() ? o.text_argument : o.text;
  if (o.hints && o.batch.empty())
    throw Error("--hints: takes a --batch table (its lines' texts become dialog hints)");
  if (!o.batch.empty()) {
    if (!text.empty()) throw Error("--batch: the lines come from the file; give no text");
    if (!o.dialog.empty())
      throw Error("--batch: a line's dialog is its text (with --hints), not --dialog");
    if (o.hints && o.recognizer == "phonetic")
      throw Error(
          "--hints: the dialogs guide the word recogniser; --recognizer phonetic takes "
          "none");
    CheckNotAnInput(o.output, {o.batch, o.mesh, o.rig, o.physics.config});
    RunBatch(o, LoadRig(o.mesh, o.rig, o.physics));
    return;
  }
  if (text.empty() && o.audio.empty())
    throw Error("nothing to say: give the text (facies say \"Hello.\" -o hello.mp4)");
  if (!o.dialog.empty() && (o.audio.empty() || !text.empty()))
    throw Error(
        "--dialog: an approximate transcript of --audio, in place of --text (which "
        "is taken as exact)");
  if (!o.dialog.empty() && o.recognizer == "phonetic")
    throw Error("--dialog: guides the word recogniser; --recognizer phonetic takes none");
  if (o.min_confidence > 0.0 && !text.empty())
    throw Error(
        "--min-confidence: applies to recognised words (--audio without its text, or with "
        "--dialog); a text is taken as exact");
  // Fail early on what does not need the speech: the format, the output's folder, the render
  // options.
  const AnimationWriteOptions write = WriteOptionsOf(o, o.format);
  const bool video = AnimationFormatFor(o.output, write, CliAnimationFormats()).name() == "mp4";
  CheckNotAnInput(o.output, {o.audio, o.mesh, o.rig, o.physics.config});
  CheckOutputFolder(o.output);
  const RenderOptions render = video ? RenderOptionsOf(o) : RenderOptions{};
  const Rig rig = LoadRig(o.mesh, o.rig, o.physics);
  std::unique_ptr<Renderer> renderer;
  // Before any output: no EGL, no file.
  if (video) renderer = std::make_unique<Renderer>(RenderBackendFromString(o.backend));
  std::unique_ptr<Recognizer> recognizer;
  const Animation said = Said(o, o.dialog.empty() ? text : o.dialog, o.audio, !o.dialog.empty(),
                              &recognizer, rig, nullptr);
  WriteAnimationFile(said, rig, o.output, write, CliAnimationFormats(render, renderer.get()),
                     {o.audio, o.mesh, o.rig, o.physics.config}, true);
}

}  // namespace

void AddSayCommand(CLI::App& app) {
  auto o = std::make_shared<SayOptions>();
  CLI::App* command = app.add_subcommand(
      "say", "Speak a sentence: the talking head as video with the voice, or the animation");
  command->add_option("text", o->text_argument, "What to say (UTF-8)");
  command->add_option("--text", o->text, "What to say; with --audio, the recording's transcript");
  command->add_option("--audio", o->audio,
                      "A recording (WAV, FLAC, OGG): with --text, its transcript is timed on it; "
                      "alone, its speech is recognised (US English, PocketSphinx)");
  command
      ->add_option("--recognizer", o->recognizer,
                   "With --audio alone: words (the word model, then their phones) or phonetic "
                   "(phones directly, for any voice)")
      ->check(CLI::IsMember({"words", "phonetic"}))
      ->capture_default_str();
  command->add_option("--dialog", o->dialog,
                      "With --audio: an approximate transcript (it may be wrong or partial) that "
                      "guides the recogniser instead of being timed as exact");
  command
      ->add_option("--min-confidence", o->min_confidence,
                   "With --audio alone: words recognised with less confidence (0-1) move the "
                   "jaw with the voice's loudness instead of showing their phonemes")
      ->check(FiniteNumber(0.0, 1.0))
      ->capture_default_str();
  command->add_option("--batch", o->batch,
                      "A dialogue table: one 'id<TAB>text[<TAB>recording]' per line; -o names "
                      "the folder");
  command->add_flag("--hints", o->hints,
                    "Batch: the texts of lines with recordings are approximate (as --dialog), "
                    "not exact transcripts");
  AddVoiceOptions(command, &o->voice, &o->rate, &o->pitch);
  command->add_flag("--ssml", o->ssml, "The text is SSML");
  command->add_option("--emotion", o->emotions, "Say it with an expression: happiness=0.5")
      ->delimiter(',');
  command->add_flag("--still", o->still, "No blinks, gaze shifts or head sway");
  command->add_option("--mesh", o->mesh, "The head (default: the built-in head)");
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  command->add_option("--camera", o->camera, "Video camera preset")->capture_default_str();
  command->add_option("--shading", o->shading, "flat, gouraud or phong")->capture_default_str();
  AddBackendOption(command, &o->backend);
  command->add_option("--size", o->size, "Video WIDTHxHEIGHT")->capture_default_str();
  command->add_option("--fps", o->fps, "Frames per second")
      ->check(FiniteNumber(1.0, 240.0))
      ->capture_default_str();
  command->add_flag("--basic-shapes", o->basic_shapes,
                    "Rhubarb cues with shapes A-F only (no G, H, X)");
  command->add_option("--targets", o->targets, TargetsHelp("arkit"));
  command->add_flag("--quantize", o->quantize,
                    "glTF: morph-target displacements as 16-bit integers (KHR_mesh_quantization; "
                    "smaller, engines must support the extension)");
  command->add_option("--format", o->format,
                      "mp4, glb, gltf, json (timeline), csv (ARKit), tsv or rhubarb-json "
                      "(mouth cues), wav; default: by the output's extension (batch: mp4)");
  AddPhysicsOptions(command, &o->physics);
  command
      ->add_option("-j,--jobs", o->jobs,
                   "Batch: lines at once (default: all cores; one with --physics)")
      ->check(WholeNumber(1, limits::kMaxThreads));
  command->add_option("-o,--output", o->output, "Output file (batch: folder)")->required();
  command->callback([o] { RunSay(*o); });
}

}  // namespace facies::cli
