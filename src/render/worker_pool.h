// A fixed set of threads that run one job together and wait for each other (private to
// render): the CPU rasterizer's phases (vertices, binning, tiles) each split over them.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace facies::internal {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);  // `threads` >= 1, the caller's included
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Runs job(worker) on every thread (the caller is worker 0) and returns when all are done;
  // rethrows the first exception a job threw.
  void Run(const std::function<void(int)>& job);

 private:
  void Loop(int worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* job_ = nullptr;
  unsigned generation_ = 0;
  int running_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace facies::internal
