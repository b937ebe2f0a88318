// A small pool of worker threads for data-parallel loops on the per-frame path: the threads are
// made once, so a parallel loop costs a wake-up, not a thread start.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace facies {

class ThreadPool {
 public:
  // `threads` in total, the calling thread included (so 1 makes no workers).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // Splits [0, n) into size() contiguous chunks, calls body(begin, end) for each (the caller
  // takes the first) and returns when all are done. Not reentrant.
  void ParallelFor(int n, const std::function<void(int, int)>& body);

 private:
  void Work(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace facies
