// Writing frames (and optionally a sound track) to an MP4 that plays in browsers: H.264,
// yuv420p, AAC, through the ffmpeg program fed over a pipe (see docs/architecture.md for why
// the program and not the libav* libraries).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "facies/core/audio.h"
#include "facies/core/image.h"

namespace facies {

struct VideoOptions {
  double fps = 30.0;
  int crf = 20;                 // x264 quality: 0 lossless .. 51 worst; 18-23 look clean
  std::filesystem::path audio;  // a WAV (or anything ffmpeg reads) to mux, or empty
  Audio sound;  // samples to mux when `audio` is empty (handed to ffmpeg as raw float PCM)
  std::string preset = "veryfast";

  void Check() const;  // throws facies::Error naming the field
};

class VideoWriter {
 public:
  // Starts ffmpeg writing to a temporary file beside `path`. Throws facies::Error when ffmpeg
  // is not installed, the folder does not exist, or the audio file is missing.
  VideoWriter(const std::filesystem::path& path, int width, int height,
              const VideoOptions& options);
  // Abandons the video (removes the temporary file) unless Finish() was called.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends a frame of the size given at construction.
  void Write(const Image& frame);
  // Waits for ffmpeg and moves the file into place. The sound track is padded with silence or
  // cut so that sound and picture end together. Throws facies::Error with ffmpeg's message.
  void Finish();
  int frames() const { return frames_; }

 private:
  std::filesystem::path path_, temporary_, log_, sound_;
  int width_, height_, frames_ = 0;
  int pipe_ = -1;
  int pid_ = -1;
  bool finished_ = false;
};

// The ffmpeg program on the PATH, or empty.
std::filesystem::path FindFfmpeg();

}  // namespace facies
