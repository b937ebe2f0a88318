// An animation rendered frame by frame into an MP4 with its sound: the "mp4" animation format
// (anim/animation_io.h) that `facies render` and `facies say` write.
#pragma once

#include <filesystem>
#include <functional>

#include "facies/anim/animation.h"
#include "facies/anim/animation_io.h"
#include "facies/render/renderer.h"
#include "facies/render/video_writer.h"
#include "facies/rig/rig.h"

namespace facies {

// Renders `animation` on `rig` at `fps` into `path` (H.264, with the animation's sound: its
// sound_file as it is, else its samples). Pipelined: frame k is encoded by ffmpeg (fed by
// VideoWriter's thread) while frame k + 1 is posed and rendered. `video` gives the encoder's
// settings (its fps and sound are the animation's). Calls `progress` (when set) with
// (0, frames) first and after each frame rendered. Returns the number of frames. Throws
// facies::Error from the renderer or ffmpeg; nothing is left at `path` then.
int RenderAnimationVideo(const Animation& animation, const Rig& rig, const RenderOptions& options,
                         double fps, const std::filesystem::path& path, Renderer* renderer,
                         const std::function<void(int, int)>& progress = {},
                         const VideoOptions& video = {});

// Adds the "mp4" format (.mp4), rendering with `options` on `renderer` and encoding with
// `video`. The table keeps the pointer: `renderer` must outlive every write through it, and a
// Renderer (one GL context) is used by one thread at a time, so each thread that writes videos
// needs its own table.
void AddVideoFormat(AnimationFormats* formats, const RenderOptions& options, Renderer* renderer,
                    const VideoOptions& video = {});

}  // namespace facies
