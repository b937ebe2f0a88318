// Writing frames (and optionally a sound track) to an MP4 that plays in browsers: H.264,
// yuv420p, AAC, through the ffmpeg program fed over a pipe (see docs/architecture.md for why
// the program and not the libav* libraries). Frames are handed to ffmpeg by a writer thread
// through a bounded queue, so that the caller renders the next frame while ffmpeg encodes.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "facies/core/audio.h"
#include "facies/core/image.h"

namespace facies {

struct VideoOptions {
  double fps = 30.0;
  int crf = 20;                 // x264 quality: 0 lossless .. 51 worst; 18-23 look clean
  std::filesystem::path audio;  // a WAV (or anything ffmpeg reads) to mux, or empty
  Audio sound;  // samples to mux when `audio` is empty (handed to ffmpeg as raw float PCM)
  // x264's preset. veryfast: at crf 20 the smallest talking-head file of the fast presets at
  // the same SSIM (superfast needs crf 27 and 1.6x the bytes, ultrafast crf 26 and 4.2x), and
  // end to end as fast within the noise (docs/performance.md, "Video encoding").
  std::string preset = "veryfast";
  // Frames waiting for the writer thread that feeds ffmpeg (1..64): Write returns once its
  // frame is queued, and blocks only while this many wait. 0 writes on the caller's thread,
  // Write returning when ffmpeg has read the frame (the serial baseline of bench/render).
  int queue = 3;
  // x264's threads; 0 lets x264 choose (1.5 per core).
  int encoder_threads = 0;

  void Check() const;  // throws facies::Error naming the field
};

class VideoWriter {
 public:
  // Starts ffmpeg writing to a temporary file beside `path`. Throws facies::Error when ffmpeg
  // is not installed, the folder does not exist, or the audio file is missing.
  VideoWriter(const std::filesystem::path& path, int width, int height,
              const VideoOptions& options);
  // Abandons the video unless Finish() was called: drops the queued frames, stops ffmpeg and
  // removes the temporary files.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends a frame of the size given at construction (a wrong size throws at once). The frame
  // is copied into a recycled buffer of the queue (the overload for a temporary takes its
  // pixels instead). A failure of ffmpeg on an earlier frame (it died or stopped reading) is
  // thrown here as ffmpeg's message, and then nothing is left at the path. Not thread-safe:
  // one thread writes.
  void Write(const Image& frame);
  void Write(Image&& frame);
  // Waits for the queued frames and ffmpeg and moves the file into place. The sound track is
  // padded with silence or cut so that sound and picture end together. Throws facies::Error
  // with ffmpeg's message; nothing is left at the path then.
  void Finish();
  int frames() const { return frames_; }  // frames written (queued included)

  struct Queue;  // the writer thread's state (video_writer.cc)

 private:
  void CheckFrame(const Image& frame) const;
  void Push(std::vector<uint8_t> rgb);
  [[noreturn]] void Fail();
  void Stop(bool abandon);

  std::filesystem::path path_, temporary_, log_, sound_;
  int width_, height_, frames_ = 0;
  int pipe_ = -1;
  int pid_ = -1;
  bool finished_ = false;
  bool failed_serial_ = false;    // a write on the caller's thread failed (queue 0)
  std::unique_ptr<Queue> queue_;  // null when VideoOptions::queue is 0
};

// The ffmpeg program on the PATH, or empty.
std::filesystem::path FindFfmpeg();

}  // namespace facies
