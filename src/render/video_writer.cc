#include "facies/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "facies/core/error.h"
#include "facies/core/file.h"

extern char** environ;

namespace facies {
namespace fs = std::filesystem;

void VideoOptions::Check() const {
  if (!(fps >= 1.0 && fps <= 240.0))
    throw Error("fps " + std::to_string(fps) + " is outside 1..240");
  if (crf < 0 || crf > 51) throw Error("crf " + std::to_string(crf) + " is outside 0..51");
  if (queue < 0 || queue > 64) throw Error("queue " + std::to_string(queue) + " is outside 0..64");
  if (encoder_threads < 0 || encoder_threads > 64)
    throw Error("encoder_threads " + std::to_string(encoder_threads) + " is outside 0..64");
  if (preset.empty() || preset.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos)
    throw Error("preset '" + preset + "' is not an x264 preset name (ultrafast .. placebo)");
}

// The writer thread's state: frames wait in `waiting` (at most `capacity`), oldest first; the
// thread writes each to ffmpeg's pipe and keeps its buffer in `spare` for the next Write.
struct VideoWriter::Queue {
  size_t capacity = 3;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<uint8_t>> waiting;
  std::vector<std::vector<uint8_t>> spare;
  bool closing = false;  // no more frames: write what waits, then stop
  bool failed = false;   // ffmpeg stopped reading (or the thread threw): the video is lost
  std::exception_ptr error;
  std::thread thread;
};

namespace {

// Writes all of `size` bytes; false when the reader has gone (EPIPE) or another error.
bool WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

void WriterLoop(VideoWriter::Queue* queue, int pipe) {
  try {
    for (;;) {
      std::vector<uint8_t> frame;
      {
        std::unique_lock<std::mutex> lock(queue->mutex);
        queue->changed.wait(lock, [&] { return !queue->waiting.empty() || queue->closing; });
        if (queue->waiting.empty()) return;  // closing, all written
        frame = std::move(queue->waiting.front());
        queue->waiting.pop_front();
      }
      queue->changed.notify_all();  // room for the next frame
      const bool written = WriteAll(pipe, frame.data(), frame.size());
      {
        const std::lock_guard<std::mutex> lock(queue->mutex);
        if (!written) {
          queue->failed = true;
          queue->waiting.clear();
        } else if (queue->spare.size() < queue->capacity + 1) {
          queue->spare.push_back(std::move(frame));
        }
      }
      queue->changed.notify_all();
      if (!written) return;
    }
  } catch (...) {
    {
      const std::lock_guard<std::mutex> lock(queue->mutex);
      queue->failed = true;
      queue->error = std::current_exception();
      queue->waiting.clear();
    }
    queue->changed.notify_all();
  }
}

}  // namespace

fs::path FindFfmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = dirs.find(':', start);
    const fs::path candidate =
        fs::path(dirs.substr(start, end == std::string::npos ? std::string::npos : end - start)) /
        "ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return {};
}

VideoWriter::VideoWriter(const fs::path& path, int width, int height, const VideoOptions& options)
    : path_(path), width_(width), height_(height) {
  options.Check();
  const fs::path ffmpeg = FindFfmpeg();
  if (ffmpeg.empty())
    throw Error("cannot write " + path.string() +
                ": ffmpeg is not installed (apt-get install ffmpeg)");
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw Error("cannot write '" + path.string() + "': the folder '" + folder.string() +
                "' does not exist");
  }
  if (!options.audio.empty() && !fs::is_regular_file(options.audio, ec)) {
    throw Error(options.audio.string() + ": no such audio file");
  }
  temporary_ = folder / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) +
                         path.extension().string());
  log_ =
      folder / ("." + path.filename().string() + ".ffmpeg" + std::to_string(::getpid()) + ".log");
  char fps[32];
  std::snprintf(fps, sizeof(fps), "%.6g", options.fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {
      ffmpeg.string(), "-y", "-nostdin", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt",
      "rgb24",         "-s", size,       "-r",        fps,     "-i", "-"};
  if (!options.audio.empty()) {
    args.insert(args.end(), {"-i", options.audio.string()});
  } else if (!options.sound.empty()) {
    // The samples as they are, little-endian float32 (what x86 and ARM hold in memory): no WAV
    // writer needed, and nothing lost to 16-bit quantisation before the AAC encoder.
    static_assert(std::endian::native == std::endian::little);
    sound_ =
        folder / ("." + path.filename().string() + ".sound" + std::to_string(::getpid()) + ".f32");
    std::ofstream out(sound_, std::ios::binary);
    out.write(reinterpret_cast<const char*>(options.sound.samples.data()),
              static_cast<std::streamsize>(options.sound.samples.size() * sizeof(float)));
    if (!out.flush()) {
      std::error_code ignored;
      fs::remove(sound_, ignored);
      throw Error("cannot write " + path.string() + ": no room for the sound track beside it");
    }
    args.insert(args.end(), {"-f", "f32le", "-ar", std::to_string(options.sound.sample_rate), "-ac",
                             "1", "-i", sound_.string()});
  }
  const bool with_sound = !options.audio.empty() || !options.sound.empty();
  // yuv420p needs even sizes: pad by a pixel where needed.
  args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset",
                           options.preset, "-crf", std::to_string(options.crf), "-pix_fmt",
                           "yuv420p", "-movflags", "+faststart"});
  if (options.encoder_threads > 0)
    args.insert(args.end(), {"-threads:v", std::to_string(options.encoder_threads)});
  if (with_sound) {
    // Pad the sound with silence and stop at the picture's end: they end together.
    args.insert(args.end(), {"-map", "0:v:0", "-map", "1:a:0", "-c:a", "aac", "-b:a", "128k", "-af",
                             "apad", "-shortest"});
  }
  args.push_back(temporary_.string());

  int fds[2];
  if (::pipe(fds) != 0) {
    const int error = errno;
    if (!sound_.empty()) fs::remove(sound_, ec);
    throw Error("cannot start ffmpeg: " + std::string(std::strerror(error)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    if (!sound_.empty()) fs::remove(sound_, ec);
    throw Error("cannot start ffmpeg: " + std::string(std::strerror(spawned)));
  }
  pid_ = pid;
  pipe_ = fds[1];
  ::signal(SIGPIPE, SIG_IGN);  // a failed ffmpeg shows as a write error, not a crash
  if (options.queue > 0) {
    queue_ = std::make_unique<Queue>();
    queue_->capacity = static_cast<size_t>(options.queue);
    queue_->thread = std::thread(WriterLoop, queue_.get(), pipe_);
  }
}

VideoWriter::~VideoWriter() {
  if (!finished_) Stop(/*abandon=*/true);
  std::error_code ec;
  if (!finished_) fs::remove(temporary_, ec);
  fs::remove(log_, ec);
  if (!sound_.empty()) fs::remove(sound_, ec);
}

// Ends the writer thread and ffmpeg. Abandoning kills ffmpeg first (a thread blocked on the
// pipe then sees EPIPE) and drops the frames that wait; otherwise the thread writes them all and
// ffmpeg, seeing the end of its input, finishes the file.
void VideoWriter::Stop(bool abandon) {
  if (abandon && pid_ > 0) ::kill(pid_, SIGKILL);
  if (queue_ && queue_->thread.joinable()) {
    {
      const std::lock_guard<std::mutex> lock(queue_->mutex);
      queue_->closing = true;
      if (abandon) queue_->waiting.clear();
    }
    queue_->changed.notify_all();
    queue_->thread.join();
  }
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
}

void VideoWriter::CheckFrame(const Image& frame) const {
  if (finished_) throw Error("cannot write a frame to " + path_.string() + ": it is finished");
  if (frame.width != width_ || frame.height != height_) {
    throw Error("frame " + std::to_string(frames_) + " is " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + ", the video is " + std::to_string(width_) + "x" +
                std::to_string(height_));
  }
  if (frame.rgb.size() != static_cast<size_t>(width_) * height_ * 3)
    throw Error("frame " + std::to_string(frames_) + " has " + std::to_string(frame.rgb.size()) +
                " bytes of RGB, not width x height x 3");
}

// ffmpeg stopped reading: Finish() throws its message and removes the temporary file.
void VideoWriter::Fail() {
  if (queue_) {
    const std::lock_guard<std::mutex> lock(queue_->mutex);
    queue_->failed = true;
  }
  Finish();
  throw Error("ffmpeg stopped reading frames while writing " + path_.string());
}

void VideoWriter::Write(const Image& frame) {
  CheckFrame(frame);
  if (!queue_) {
    if (!WriteAll(pipe_, frame.rgb.data(), frame.rgb.size())) {
      failed_serial_ = true;
      Fail();
    }
    ++frames_;
    return;
  }
  std::vector<uint8_t> buffer;
  {
    std::unique_lock<std::mutex> lock(queue_->mutex);
    if (!queue_->failed && !queue_->spare.empty()) {
      buffer = std::move(queue_->spare.back());
      queue_->spare.pop_back();
    }
  }
  buffer.assign(frame.rgb.begin(), frame.rgb.end());  // within the recycled capacity
  Push(std::move(buffer));
}

void VideoWriter::Write(Image&& frame) {
  CheckFrame(frame);
  if (!queue_) {
    Write(static_cast<const Image&>(frame));
    return;
  }
  Push(std::move(frame.rgb));
}

void VideoWriter::Push(std::vector<uint8_t> rgb) {
  bool failed = false;
  {
    std::unique_lock<std::mutex> lock(queue_->mutex);
    queue_->changed.wait(
        lock, [&] { return queue_->failed || queue_->waiting.size() < queue_->capacity; });
    failed = queue_->failed;
    if (!failed) queue_->waiting.push_back(std::move(rgb));
  }
  if (failed) Fail();
  queue_->changed.notify_all();
  ++frames_;
}

void VideoWriter::Finish() {
  if (finished_) return;
  Stop(/*abandon=*/false);
  int status = 0;
  if (pid_ > 0) ::waitpid(pid_, &status, 0);
  pid_ = -1;
  bool failed = failed_serial_;
  std::exception_ptr error;
  if (queue_) {
    const std::lock_guard<std::mutex> lock(queue_->mutex);
    failed = failed || queue_->failed;
    error = queue_->error;
  }
  finished_ = true;
  std::error_code ec;
  if (!sound_.empty()) fs::remove(sound_, ec);
  if (failed || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || frames_ == 0) {
    std::string message;
    try {
      message = ReadFileToString(log_);
    } catch (const Error&) {
    }
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    fs::remove(temporary_, ec);
    fs::remove(log_, ec);
    if (error) std::rethrow_exception(error);
    if (message.empty() && WIFSIGNALED(status))
      message = "ffmpeg was killed by signal " + std::to_string(WTERMSIG(status));
    if (message.empty() && failed) message = "ffmpeg stopped reading frames";
    throw Error("ffmpeg could not write " + path_.string() +
                (frames_ == 0 && !failed ? ": no frames"
                 : message.empty()       ? ""
                                         : ": " + message.substr(message.rfind('\n') + 1)));
  }
  fs::remove(log_, ec);
  fs::rename(temporary_, path_, ec);
  if (ec) throw Error("cannot write " + path_.string() + ": " + ec.message());
}

}  // namespace facies
