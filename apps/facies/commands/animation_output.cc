#include "commands/animation_output.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <string_view>

#include "commands/common.h"
#include "commands/progress.h"
#include "facies/core/error.h"
#include "facies/core/limits.h"
#if FACIES_WITH_RENDER
#include "facies/render/animation_video.h"
#endif
#if FACIES_WITH_SPEECH
#include "facies/speech/speech_formats.h"
#endif

namespace facies::cli {

#if FACIES_WITH_RENDER
AnimationFormats CliAnimationFormats(const RenderOptions& video, Renderer* renderer,
                                     const VideoOptions& encoder) {
#else
AnimationFormats CliAnimationFormats() {
#endif
  AnimationFormats formats = AnimationFormats::Builtin();
#if FACIES_WITH_SPEECH
  AddSpeechFormats(&formats);
#endif
#if FACIES_WITH_RENDER
  AddVideoFormat(&formats, video, renderer, encoder);
#endif
  return formats;
}

void WriteAnimationFile(const Animation& animation, const Rig& rig,
                        const std::filesystem::path& path, AnimationWriteOptions options,
                        const AnimationFormats& formats, const std::vector<std::string>& inputs,
                        bool progress) {
  const std::vector<std::filesystem::path> files =
      AnimationOutputs(animation, rig, path, options, formats);
  for (const std::filesystem::path& file : files) {
    CheckNotAnInput(file, inputs);
    CheckOutputFolder(file);
  }
  std::unique_ptr<Progress> bar;
  const std::string label =
      AnimationFormatFor(path, options, formats).name() == "mp4" ? "render" : "write";
  if (progress) {
    options.progress = [&bar, &label](int done, int total) {
      if (done == 0)
        bar = std::make_unique<Progress>(label, total);
      else
        bar->Update(done);
    };
  }
  const AnimationWriteSummary summary = WriteAnimation(animation, rig, path, options, formats);
  std::printf("wrote %s (%s)\n", path.c_str(), summary.description.c_str());
  if (files.size() > 1 && files.back().extension() == ".wav" && path.extension() != ".wav") {
    std::printf("wrote %s (the sound, %.2f s)\n", files.back().c_str(), animation.sound.Duration());
  }
}

void ParseTargets(const std::string& value, AnimationWriteOptions* options) {
  if (value.empty()) return;
  size_t begin = 0;
  while (begin <= value.size()) {
    const size_t comma = std::min(value.find(',', begin), value.size());
    const std::string word = value.substr(begin, comma - begin);
    if (word == "params" || word == "arkit" || word == "baked") {
      options->targets = word;
    } else if (word == "used" || word == "all") {
      options->only_moved_targets = word == "used";
    } else {
      throw Error("--targets: unknown value '" + Excerpt(word) +
                  "' (expected params, arkit or baked); add ',used' for only the targets the "
                  "animation moves");
    }
    begin = comma + 1;
  }
}

std::string TargetsHelp(const std::string& default_set) {
  return "glTF morph targets: params (the rig's own shapes), arkit (the 52) or baked (one per "
         "frame), and/or used (only those the animation moves; default all), e.g. arkit,used. "
         "Default set: " +
         default_set;
}

#if FACIES_WITH_RENDER
void ParseSize(const std::string& size, RenderOptions* options) {
  // Strictly WIDTHxHEIGHT in digits: sscanf's %d would wrap 4294967360 to 64.
  const size_t x = size.find('x');
  int64_t width = 0, height = 0;
  if (x == std::string::npos || !ParseWhole(std::string_view(size).substr(0, x), &width) ||
      !ParseWhole(std::string_view(size).substr(x + 1), &height)) {
    throw Error("--size: expected WIDTHxHEIGHT in pixels (e.g. 1280x720), got '" + Excerpt(size) +
                "'");
  }
  // Beyond int, beyond any frame: said with the number as written.
  constexpr int64_t kLargest = std::numeric_limits<int>::max();
  if (width > kLargest || height > kLargest) {
    throw Error(
        "--size: " +
        (width > kLargest ? "width " + std::to_string(width) : "height " + std::to_string(height)) +
        " is far beyond any frame facies renders");
  }
  // The size's own limits, apart from the other options' (their errors name them).
  RenderOptions size_only;
  size_only.width = static_cast<int>(width);
  size_only.height = static_cast<int>(height);
  try {
    size_only.Check();
  } catch (const Error& e) {
    throw Error(std::string("--size: ") + e.what());
  }
  options->width = size_only.width;
  options->height = size_only.height;
}

#endif

}  // namespace facies::cli
