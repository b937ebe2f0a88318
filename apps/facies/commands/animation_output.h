// What the verbs that write animations share (say, animate, render): the table of formats the
// CLI writes, writing one animation with its report, and the --size option.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "facies/anim/animation_io.h"
#include "facies/render/renderer.h"

namespace facies::cli {

// Every animation format: anim's, speech's and the video (rendered with `video` on `renderer`,
// which must outlive the table's use; null when no video is written).
AnimationFormats CliAnimationFormats(const RenderOptions& video = {}, Renderer* renderer = nullptr);

// Writes the animation (and its sound beside, where the format holds none) after checking that
// no output is one of `inputs` and that the folder exists; prints "wrote PATH (what)" for each
// file, with a progress bar when `progress`.
void WriteAnimationFile(const Animation& animation, const Rig& rig,
                        const std::filesystem::path& path, AnimationWriteOptions options,
                        const AnimationFormats& formats, const std::vector<std::string>& inputs,
                        bool progress);

// "--size WxH" into options.width/height, checked (names the option on error).
void ParseSize(const std::string& size, RenderOptions* options);

}  // namespace facies::cli
