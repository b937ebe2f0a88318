// Progress of long jobs on stderr: a bar with frames done, frames per second and time left on
// a terminal; one line per 10% otherwise (logs, CI).
#pragma once

#include <chrono>
#include <string>

namespace facies::cli {

class Progress {
 public:
  // `unit` names what is counted ("frames", "lines").
  Progress(std::string what, int total, std::string unit = "frames");
  void Update(int done);  // call after each item; the last call finishes the line
 private:
  std::string what_;
  std::string unit_;
  int total_;
  int last_tenth_ = -1;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace facies::cli
