// An animation rendered frame by frame into an MP4 with its sound: the "mp4" animation format
// (anim/animation_io.h) that `facies render` and `facies say` write.
#pragma once

#include <filesystem>
#include <functional>

#include "facies/anim/animation.h"
#include "facies/anim/animation_io.h"
#include "facies/render/renderer.h"
#include "facies/rig/rig.h"

namespace facies {

// Renders `animation` on `rig` at `fps` into `path` (H.264, with the animation's sound: its
// sound_file as it is, else its samples). Calls `progress` (when set) with (0, frames) first and
// after each frame. Returns
// the number of frames. Throws facies::Error from the renderer or ffmpeg; nothing is left at
// `path` then.
int RenderAnimationVideo(const Animation& animation, const Rig& rig, const RenderOptions& options,
                         double fps, const std::filesystem::path& path, Renderer* renderer,
                         const std::function<void(int, int)>& progress = {});

// Adds the "mp4" format (.mp4), rendering with `options` on `renderer`. The table keeps the
// pointer: `renderer` must outlive every write through it, and a Renderer (one GL context) is
// used by one thread at a time, so each thread that writes videos needs its own table.
void AddVideoFormat(AnimationFormats* formats, const RenderOptions& options, Renderer* renderer);

}  // namespace facies
