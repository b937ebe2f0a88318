// Writing and reading animations in every format facies knows, chosen by extension or by name,
// through one table of formats (as MeshFormat is for meshes). anim's own formats are built in
// (AnimationFormats::Builtin()); the speech module adds sound and mouth cues (AddSpeechFormats,
// speech/speech_formats.h) and the render module video (AddVideoFormat, render/animation_video.h).
// docs/formats.md, "Animation formats", lists what each holds.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "facies/anim/animation.h"
#include "facies/rig/rig.h"

namespace facies {

struct AnimationWriteOptions {
  std::string format;  // a format's name ("glb", "rhubarb-json"); empty: by the path's extension
  double fps = 0.0;    // frames per second of sampled formats; 0: the timeline's
  // glTF morph targets: "params" (the rig's own shapes), "arkit" (ARKit's 52; a rig motion is
  // retargeted onto them) or "baked" (one exact target per frame). Empty: arkit when every
  // track is an ARKit shape, else params.
  std::string targets;
  // glTF: only the morph targets the animation moves (a weight other than 0 at some key); the
  // rest of the set is dropped ("--targets used"). The params set keeps only those anyway.
  bool only_moved_targets = false;
  // glTF: morph-target displacements as 16-bit integers (KHR_mesh_quantization;
  // GltfWriteOptions::quantize_morph_targets).
  bool quantize = false;
  bool extended_mouth_shapes = true;  // mouth cues: Rhubarb's G, H and X too
  // A format that holds no sound gets the animation's sound as a WAV beside it (same name,
  // .wav), when it has one that is not a recording (sound_file: the user has that file) and a
  // "wav" format is registered.
  bool sound_beside = true;
  // Called before the first frame of a sampled format (0, frames in all) and after each
  // (frames done, frames in all); may be empty.
  std::function<void(int, int)> progress;
};

// What one format can hold, for the table and for choosing.
struct AnimationFormat {
  std::vector<std::string> names;       // the first is the format's name, the others aliases
  std::vector<std::string> extensions;  // lower case, with the dot (".glb"); none: by name only
  std::string motion;                   // what of the motion it keeps, in words
  bool key_states = false;              // keeps key-state blends
  bool sound = false;                   // holds the sound itself
  using Writer = std::function<std::string(
      const Animation&, const Rig&, const std::filesystem::path&, const AnimationWriteOptions&)>;
  using Reader = std::function<Animation(const std::filesystem::path&, const Rig&)>;
  // Writes the file(s) at the path (atomically) and returns what was written, in words ("62
  // frames at 30 fps"). Throws facies::Error when the animation has nothing the format holds.
  Writer write;
  Reader read;  // empty when facies does not read the format
  // The files the writer makes for a path (an OBJ sequence makes one per frame); empty: just
  // the path.
  std::function<std::vector<std::filesystem::path>(
      const Animation&, const Rig&, const std::filesystem::path&, const AnimationWriteOptions&)>
      outputs;

  const std::string& name() const { return names.front(); }
};

class AnimationFormats {
 public:
  // GLB, glTF, JSON (timeline; reads scenes too), CSV (ARKit / Live Link), PC2, OBJ sequence.
  static AnimationFormats Builtin();

  // Adds a format, or replaces the one with the same name.
  void Add(AnimationFormat format);
  const std::vector<AnimationFormat>& all() const { return formats_; }
  // nullptr when no format has the name (or alias).
  const AnimationFormat* Find(std::string_view name) const;
  // By name; throws facies::Error listing the names when it is unknown.
  const AnimationFormat& Named(std::string_view name) const;
  // By the path's extension (any case); throws facies::Error naming the path and listing the
  // extensions when it is unknown.
  const AnimationFormat& ForPath(const std::filesystem::path& path) const;
  // By the path's extension (any case); nullptr when no format has it.
  const AnimationFormat* FindForPath(const std::filesystem::path& path) const;
  // The names, comma-separated ("mp4, glb, gltf, ..."), for help texts.
  std::string Names() const;
  // One line per format: name, extensions, motion, key states, sound, read.
  std::string Table() const;

 private:
  std::vector<AnimationFormat> formats_;
};

// The format WriteAnimation() would use.
const AnimationFormat& AnimationFormatFor(const std::filesystem::path& path,
                                          const AnimationWriteOptions& options,
                                          const AnimationFormats& formats);

struct AnimationWriteSummary {
  std::vector<std::filesystem::path> files;  // in the order written: the sound beside last
  std::string description;                   // the format's words on what it wrote
};

// Every file WriteAnimation() would write, so that a caller can refuse to overwrite its inputs
// before any work.
std::vector<std::filesystem::path> AnimationOutputs(const Animation& animation, const Rig& rig,
                                                    const std::filesystem::path& path,
                                                    const AnimationWriteOptions& options,
                                                    const AnimationFormats& formats);
// Writes the animation in the format of options.format or of the path's extension, and its sound
// beside it when the format holds none (options.sound_beside).
AnimationWriteSummary WriteAnimation(const Animation& animation, const Rig& rig,
                                     const std::filesystem::path& path,
                                     const AnimationWriteOptions& options = {},
                                     const AnimationFormats& formats = AnimationFormats::Builtin());

// Reads any animation a format of the table reads, by extension: a scene or timeline (.json, and
// any extension the table does not know), a Live Link CSV (.csv), a glTF with a weight animation
// (.glb, .gltf). Key-state meshes are
// loaded (relative to the file's folder) and must have the rig's vertex count.
Animation ReadAnimation(const std::filesystem::path& path, const Rig& rig,
                        const AnimationFormats& formats = AnimationFormats::Builtin());

// Poses every frame at `fps` (key states included) and calls visit(frame, positions); `progress`
// (may be empty) gets (0, frames) first and (done, frames) after each. Returns the frame count.
// What the sampled formats (PC2, OBJ sequences, video) share.
int ForEachPosedFrame(const Animation& animation, const Rig& rig, double fps,
                      const std::function<void(int, int)>& progress,
                      const std::function<void(int, const Positions&)>& visit);

// True when every track of the timeline is an ARKit shape ("arkit:jawOpen").
bool IsArkitOnly(const Timeline& timeline);

}  // namespace facies
