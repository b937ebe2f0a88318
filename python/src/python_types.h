// Types and conversions that more than one binding file uses.
#pragma once

#include <mutex>

#include "common.h"
#include "facies/core/audio.h"
#include "facies/core/image.h"
#include "facies/core/thread_pool.h"

namespace facies {
class Rig;
}

namespace facies::python {

// A ThreadPool with the lock that keeps two Python threads from running it at once
// (ThreadPool::ParallelFor is not reentrant).
struct SharedPool {
  explicit SharedPool(int threads) : pool(threads) {}
  ThreadPool pool;
  std::mutex mutex;
};

// An image as an (H, W, 3) uint8 array that owns its pixels (no copy), and back (a copy).
py::array_t<uint8_t> ImageToArray(Image image);
Image ArrayToImage(const py::handle& object);
// An Audio, or an (N,) float array with its rate, as Audio.
Audio ToAudio(const py::handle& samples, int sample_rate);

// Rig parameters from an (P,) array or a {name: value} dict (others at rest), for `rig`.
std::vector<float> ParamsOf(const Rig& rig, const py::handle& params);
// The same into `values`, reusing its memory.
void ParamsInto(const Rig& rig, const py::handle& params, std::vector<float>* values);

// The lock that serialises posing a rig that has skin stages (a tissue simulation keeps state
// between frames and wants them from one thread): locked only for such rigs.
std::unique_lock<std::mutex> StageLock(const Rig& rig);

}  // namespace facies::python
