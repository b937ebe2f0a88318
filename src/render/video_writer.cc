#include "facies/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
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
}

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
}

VideoWriter::~VideoWriter() {
  if (pipe_ >= 0) ::close(pipe_);
  if (pid_ > 0) {
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  std::error_code ec;
  if (!finished_) fs::remove(temporary_, ec);
  fs::remove(log_, ec);
  if (!sound_.empty()) fs::remove(sound_, ec);
}

void VideoWriter::Write(const Image& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw Error("frame " + std::to_string(frames_) + " is " + std::to_string(frame.width) + "x" +
                std::to_string(frame.height) + ", the video is " + std::to_string(width_) + "x" +
                std::to_string(height_));
  }
  const char* data = reinterpret_cast<const char*>(frame.rgb.data());
  size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      Finish();  // reports ffmpeg's own message
      throw Error("ffmpeg stopped reading frames while writing " + path_.string());
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  ++frames_;
}

void VideoWriter::Finish() {
  if (finished_) return;
  if (pipe_ >= 0) ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  if (pid_ > 0) ::waitpid(pid_, &status, 0);
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || frames_ == 0) {
    std::string message;
    try {
      message = ReadFileToString(log_);
    } catch (const Error&) {
    }
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    std::error_code ec;
    fs::remove(temporary_, ec);
    finished_ = true;
    throw Error("ffmpeg could not write " + path_.string() +
                (frames_ == 0      ? ": no frames"
                 : message.empty() ? ""
                                   : ": " + message.substr(message.rfind('\n') + 1)));
  }
  std::error_code ec;
  fs::rename(temporary_, path_, ec);
  finished_ = true;
  if (ec) throw Error("cannot write " + path_.string() + ": " + ec.message());
}

}  // namespace facies
