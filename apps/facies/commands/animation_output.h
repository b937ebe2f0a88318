// What the verbs that write animations share (say, animate, render): the table of formats the
// CLI writes, writing one animation with its report, and the --size option.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "facies/anim/animation_io.h"
#if FACIES_WITH_RENDER
#include "facies/render/renderer.h"
#include "facies/render/video_writer.h"
#endif

namespace facies::cli {

// Every animation format of this build: anim's, speech's (FACIES_WITH_SPEECH) and the video
// (FACIES_WITH_RENDER: rendered with `video` on `renderer`, which must outlive the table's use,
// and encoded with `encoder`; null: listed but not written).
#if FACIES_WITH_RENDER
AnimationFormats CliAnimationFormats(const RenderOptions& video = {}, Renderer* renderer = nullptr,
                                     const VideoOptions& encoder = {});
#else
AnimationFormats CliAnimationFormats();
#endif

// Writes the animation (and its sound beside, where the format holds none) after checking that
// no output is one of `inputs` and that the folder exists; prints "wrote PATH (what)" for each
// file, with a progress bar when `progress`.
void WriteAnimationFile(const Animation& animation, const Rig& rig,
                        const std::filesystem::path& path, AnimationWriteOptions options,
                        const AnimationFormats& formats, const std::vector<std::string>& inputs,
                        bool progress);

// "--targets": a morph-target set (params, arkit or baked) and/or which of its targets (all, or
// used: only those the animation moves), comma-separated: "arkit", "used", "arkit,used". Sets
// options.targets (left as it was without a set) and options.only_moved_targets.
void ParseTargets(const std::string& value, AnimationWriteOptions* options);
// The help text of --targets; `default_set` says what the verb writes without one.
std::string TargetsHelp(const std::string& default_set);

#if FACIES_WITH_RENDER
// "--size WxH" into options.width/height, checked (names the option on error).
void ParseSize(const std::string& size, RenderOptions* options);
#endif

}  // namespace facies::cli
