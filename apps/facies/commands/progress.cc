#include "commands/progress.h"

#include <unistd.h>

#include <cstdio>

namespace facies::cli {

Progress::Progress(std::string what, int total, std::string unit)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::Update(int done) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? done / seconds : 0.0;
  const double left = rate > 0 ? (total_ - done) / rate : 0.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d %s, %.1f per second, %.1f s left ", what_.c_str(),
                 filled, "##############################", kWidth - filled, "", done, total_,
                 unit_.c_str(), rate, left);
    if (done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    return;
  }
  const int tenth = total_ > 0 ? 10 * done / total_ : 10;
  if (tenth != last_tenth_) {
    last_tenth_ = tenth;
    std::fprintf(stderr, "%s: %d%% (%d/%d %s, %.1f per second)\n", what_.c_str(), 10 * tenth, done,
                 total_, unit_.c_str(), rate);
  }
}

}  // namespace facies::cli
