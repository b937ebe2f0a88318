#include "facies/anim/animation_io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "facies/anim/animation_export.h"
#include "facies/anim/arkit_retarget.h"
#include "facies/anim/scene.h"
#include "facies/anim/timeline_io.h"
#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/core/file.h"
#include "facies/core/io/obj.h"

namespace facies {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

double FpsOf(const Animation& animation, const AnimationWriteOptions& options) {
  return options.fps > 0 ? options.fps : animation.timeline.fps;
}

const KeyStates* StatesOf(const Animation& animation) {
  return animation.states.empty() ? nullptr : &animation.states;
}

std::string Printf(const char* format, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, format, values...);
  return text;
}

// The timeline as ARKit weights: as it is when it moves ARKit shapes only, else the rig's
// motion retargeted onto them.
Timeline ArkitTimeline(const Animation& animation, const Rig& rig, double fps) {
  return IsArkitOnly(animation.timeline) ? animation.timeline
                                         : RetargetToArkit(animation.timeline, rig, fps);
}

std::string WriteGltfAnimation(const Animation& animation, const Rig& rig, const fs::path& path,
                               const AnimationWriteOptions& options) {
  const double fps = FpsOf(animation, options);
  // A skin stage (tissue physics) moves the skin in ways no fixed shape holds: its frames are
  // baked.
  const bool staged = !rig.skin_stages().empty();
  const std::string targets =
      !options.targets.empty()
          ? options.targets
          : (staged ? "baked" : (IsArkitOnly(animation.timeline) ? "arkit" : "params"));
  if (staged && targets != "baked") {
    throw Error(path.string() + ": targets " + Excerpt(targets) +
                ": the rig's skin stages (physics) move the skin beyond its shapes; use baked");
  }
  const TimelineSampler sampler(animation.timeline, rig);
  GltfScene scene;
  if (targets == "baked") {
    scene = MakeBakedAnimation(rig, sampler, fps, StatesOf(animation));
  } else if (targets == "arkit") {
    if (StatesOf(animation) != nullptr)
      throw Error(path.string() + ": key states need params or baked morph targets, not arkit");
    scene = MakeArkitAnimation(rig, ArkitTimeline(animation, rig, fps), fps);
  } else if (targets == "params") {
    scene = MakeParamsAnimation(rig, sampler, fps, StatesOf(animation));
  } else {
    throw Error("targets: unknown value '" + Excerpt(targets) +
                "' (expected params, arkit or baked)");
  }
  const int dropped = options.only_moved_targets ? KeepMovedTargets(&scene) : 0;
  GltfWriteOptions gltf;
  gltf.quantize_morph_targets = options.quantize;
  WriteGltf(scene, path, gltf);
  std::string kept = Printf("%zu %s morph targets", scene.mesh.morph_targets.size(),
                            targets == "arkit" ? "ARKit" : targets.c_str());
  if (options.only_moved_targets) kept += Printf(" (the ones it moves; %d dropped)", dropped);
  return kept + Printf(", %d frames at %g fps%s", sampler.NumFrames(fps), fps,
                       options.quantize ? ", quantized" : "");
}

std::string WriteTimelineFile(const Animation& animation, const Rig&, const fs::path& path,
                              const AnimationWriteOptions&) {
  WriteTimeline(animation.timeline, path);
  return Printf("timeline, %zu layers, %.2f s", animation.timeline.layers.size(),
                animation.timeline.duration);
}

std::string WriteArkitCsv(const Animation& animation, const Rig& rig, const fs::path& path,
                          const AnimationWriteOptions& options) {
  const double fps = FpsOf(animation, options);
  const auto frames = SampleArkitWeights(ArkitTimeline(animation, rig, fps), fps);
  WriteFileAtomically(path, ArkitCsvToString(frames, fps));
  return Printf("ARKit CSV, %zu frames at %g fps%s", frames.size(), fps,
                IsArkitOnly(animation.timeline) ? "" : ", retargeted onto ARKit's shapes");
}

std::string WritePc2(const Animation& animation, const Rig& rig, const fs::path& path,
                     const AnimationWriteOptions& options) {
  const double fps = FpsOf(animation, options);
  std::vector<Positions> frames;
  ForEachPosedFrame(animation, rig, fps, options.progress,
                    [&](int, const Positions& positions) { frames.push_back(positions); });
  WritePointCache(frames, fps, path);
  return Printf("%zu frames of %d points at %g fps", frames.size(), rig.rest().NumVertices(), fps);
}

// An OBJ sequence: OUT_0000.obj, OUT_0001.obj, ... (one MTL shared by all).
fs::path SequenceFrame(const fs::path& path, int frame) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%04d.obj", frame);
  return fs::path(path).replace_extension().string() + suffix;
}

std::vector<fs::path> ObjSequenceFiles(const Animation& animation, const Rig& rig,
                                       const fs::path& path, const AnimationWriteOptions& options) {
  const int frames = TimelineSampler(animation.timeline, rig).NumFrames(FpsOf(animation, options));
  std::vector<fs::path> files;
  for (int f = 0; f < frames; ++f) files.push_back(SequenceFrame(path, f));
  return files;
}

std::string WriteObjSequence(const Animation& animation, const Rig& rig, const fs::path& path,
                             const AnimationWriteOptions& options) {
  const double fps = FpsOf(animation, options);
  Mesh frame = rig.rest();
  const int frames =
      ForEachPosedFrame(animation, rig, fps, options.progress, [&](int f, const Positions& p) {
        frame.positions = p;
        WriteObj(frame, SequenceFrame(path, f));
      });
  return Printf("OBJ sequence %s .. %s, %d frames at %g fps",
                SequenceFrame(path, 0).filename().c_str(),
                SequenceFrame(path, frames - 1).filename().c_str(), frames, fps);
}

Animation WithStates(Timeline timeline, const fs::path& path, const Rig& rig) {
  Animation animation;
  animation.states = KeyStates(timeline, AnimationFolder(path), rig.rest().NumVertices());
  animation.timeline = std::move(timeline);
  return animation;
}

}  // namespace

int ForEachPosedFrame(const Animation& animation, const Rig& rig, double fps,
                      const std::function<void(int, int)>& progress,
                      const std::function<void(int, const Positions&)>& visit) {
  const TimelineSampler sampler(animation.timeline, rig);
  const int frames = sampler.NumFrames(fps);
  RigParams params;
  Positions positions;
  const SkinSequence sequence(rig, fps);
  if (progress) progress(0, frames);
  for (int f = 0; f < frames; ++f) {
    PoseAt(rig, sampler, StatesOf(animation), f / fps, &params, &positions);
    visit(f, positions);
    if (progress) progress(f + 1, frames);
  }
  return frames;
}

bool IsArkitOnly(const Timeline& timeline) {
  for (const Layer& layer : timeline.layers) {
    for (const Track& track : layer.tracks) {
      if (!track.name.starts_with("arkit:")) return false;
    }
  }
  return true;
}

AnimationFormats AnimationFormats::Builtin() {
  AnimationFormats formats;
  const auto read_gltf = [](const fs::path& path, const Rig& rig) {
    return WithStates(TimelineFromGltf(path), path, rig);
  };
  formats.Add({{"glb"},
               {".glb"},
               "morph targets (the rig's shapes, ARKit's 52, or baked frames) and their weights",
               true,
               false,
               WriteGltfAnimation,
               read_gltf,
               {}});
  formats.Add({{"gltf"},
               {".gltf"},
               "as glb, with the buffers inside the JSON",
               true,
               false,
               WriteGltfAnimation,
               read_gltf,
               {}});
  formats.Add({{"json", "timeline"},
               {".json"},
               "the timeline, exact (reads scene scripts too)",
               true,
               false,
               WriteTimelineFile,
               [](const fs::path& path, const Rig& rig) {
                 return WithStates(ReadSceneOrTimeline(path), path, rig);
               },
               {}});
  formats.Add({{"csv", "arkit"},
               {".csv"},
               "ARKit's 52 weights per frame (Live Link Face); a rig motion is retargeted",
               false,
               false,
               WriteArkitCsv,
               [](const fs::path& path, const Rig& rig) {
                 return WithStates(ReadArkitCsv(path), path, rig);
               },
               {}});
  formats.Add({{"pc2"},
               {".pc2"},
               "every vertex per frame (Blender's point cache)",
               true,
               false,
               WritePc2,
               {},
               {}});
  formats.Add({{"obj"},
               {".obj"},
               "every vertex per frame, one OBJ per frame",
               true,
               false,
               WriteObjSequence,
               {},
               ObjSequenceFiles});
  return formats;
}

void AnimationFormats::Add(AnimationFormat format) {
  FACIES_CHECK(!format.names.empty() && format.write);
  for (AnimationFormat& existing : formats_) {
    if (existing.name() == format.name()) {
      existing = std::move(format);
      return;
    }
  }
  formats_.push_back(std::move(format));
}

const AnimationFormat* AnimationFormats::Find(std::string_view name) const {
  for (const AnimationFormat& format : formats_) {
    if (std::find(format.names.begin(), format.names.end(), name) != format.names.end())
      return &format;
  }
  return nullptr;
}

const AnimationFormat& AnimationFormats::Named(std::string_view name) const {
  if (const AnimationFormat* format = Find(name)) return *format;
  throw Error("unknown animation format '" + Excerpt(std::string(name)) + "' (expected " + Names() +
              ")");
}

const AnimationFormat* AnimationFormats::FindForPath(const fs::path& path) const {
  const std::string extension = Lower(path.extension().string());
  for (const AnimationFormat& format : formats_) {
    if (std::find(format.extensions.begin(), format.extensions.end(), extension) !=
        format.extensions.end())
      return &format;
  }
  return nullptr;
}

const AnimationFormat& AnimationFormats::ForPath(const fs::path& path) const {
  if (const AnimationFormat* format = FindForPath(path)) return *format;
  const std::string extension = Lower(path.extension().string());
  std::string known;
  for (const AnimationFormat& format : formats_) {
    for (const std::string& e : format.extensions) known += (known.empty() ? "" : ", ") + e;
  }
  throw Error(path.string() + ": unknown animation format '" + Excerpt(extension) + "' (expected " +
              known + ")");
}

std::string AnimationFormats::Names() const {
  std::string names;
  for (const AnimationFormat& format : formats_) {
    for (const std::string& name : format.names) names += (names.empty() ? "" : ", ") + name;
  }
  return names;
}

std::string AnimationFormats::Table() const {
  std::string table;
  for (const AnimationFormat& format : formats_) {
    std::string extensions;
    for (const std::string& e : format.extensions)
      extensions += (extensions.empty() ? "" : " ") + e;
    table += Printf("%-13s %-6s %s%s%s%s\n", format.name().c_str(),
                    extensions.empty() ? "-" : extensions.c_str(), format.motion.c_str(),
                    format.key_states ? "; key states" : "", format.sound ? "; sound" : "",
                    format.read ? "; read and written" : "");
  }
  return table;
}

const AnimationFormat& AnimationFormatFor(const fs::path& path,
                                          const AnimationWriteOptions& options,
                                          const AnimationFormats& formats) {
  return options.format.empty() ? formats.ForPath(path) : formats.Named(options.format);
}

namespace {

bool WritesSoundBeside(const Animation& animation, const AnimationFormat& format,
                       const AnimationWriteOptions& options, const AnimationFormats& formats) {
  // A recording is the user's own file: it is muxed or named, never copied.
  return options.sound_beside && !format.sound && !animation.sound.empty() &&
         animation.sound_file.empty() && formats.Find("wav") != nullptr;
}

fs::path SoundBeside(const fs::path& path) { return fs::path(path).replace_extension(".wav"); }

}  // namespace

std::vector<fs::path> AnimationOutputs(const Animation& animation, const Rig& rig,
                                       const fs::path& path, const AnimationWriteOptions& options,
                                       const AnimationFormats& formats) {
  const AnimationFormat& format = AnimationFormatFor(path, options, formats);
  std::vector<fs::path> files =
      format.outputs ? format.outputs(animation, rig, path, options) : std::vector<fs::path>{path};
  if (WritesSoundBeside(animation, format, options, formats)) files.push_back(SoundBeside(path));
  return files;
}

AnimationWriteSummary WriteAnimation(const Animation& animation, const Rig& rig,
                                     const fs::path& path, const AnimationWriteOptions& options,
                                     const AnimationFormats& formats) {
  const AnimationFormat& format = AnimationFormatFor(path, options, formats);
  AnimationWriteSummary summary;
  summary.files = AnimationOutputs(animation, rig, path, options, formats);
  summary.description = format.write(animation, rig, path, options);
  if (WritesSoundBeside(animation, format, options, formats)) {
    AnimationWriteOptions sound = options;
    sound.format = "wav";
    formats.Named("wav").write(animation, rig, SoundBeside(path), sound);
  }
  return summary;
}

Animation ReadAnimation(const fs::path& path, const Rig& rig, const AnimationFormats& formats) {
  // Any other extension is read as JSON, by content (a scene or a timeline): scripts are
  // often kept as .scene or without an extension, and the reader's errors name the file.
  const AnimationFormat* known = formats.FindForPath(path);
  const AnimationFormat& format = known != nullptr ? *known : formats.Named("json");
  if (!format.read) {
    throw Error(path.string() + ": facies writes " + format.name() +
                " animations but does not read them");
  }
  return format.read(path, rig);
}

}  // namespace facies
