// Live Link Face input driving a facies head (`facies live --from-livelink`): the packets of any
// face (an iPhone's Live Link Face app) mapped onto the rig (LiveLinkMapping::ToParams) and kept
// as an animation of the rig's parameters, to write with WriteAnimation or pose frame by frame.
// A face crosses the network as 61 numbers a frame, not pixels.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "facies/anim/animation.h"
#include "facies/live/livelink_mapping.h"
#include "facies/live/livelink_receiver.h"
#include "facies/rig/rig.h"

namespace facies {

// Frames received, mapped and timed. Keeps a pointer to the rig, which must outlive it.
class LiveLinkTake {
 public:
  explicit LiveLinkTake(const Rig& rig);
  // A frame: its pose (kept), timed by its frame number at its frame rate from the take's first
  // frame; a frame number not after the last one's (the sender restarted) follows it by one
  // frame, so that times always increase.
  void Add(const LiveLinkFrame& frame);
  int64_t frames() const { return static_cast<int64_t>(times_.size()); }
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  const RigParams& last() const { return last_; }
  // The take as an animation: one linear track per rig parameter that moves, a key a frame.
  Animation ToAnimation() const;

 private:
  const Rig* rig_;
  LiveLinkMapping mapping_;
  std::vector<double> times_;
  std::vector<std::vector<float>> poses_;  // per frame, the rig's parameters
  RigParams last_;
  int64_t first_frame_number_ = 0;
  double frame_seconds_ = 1.0 / 60.0;
};

struct LiveLinkInputOptions {
  int64_t frames = 0;         // stop after this many well-formed frames (0: no limit)
  double seconds = 0.0;       // stop after this much take time (0: no limit)
  double idle_seconds = 0.0;  // stop when nothing came for this long, once frames came (0: never)
  void Check() const;
};

struct LiveLinkInputSummary {
  int64_t frames = 0;     // well-formed packets taken
  int64_t malformed = 0;  // packets refused (counted and skipped)
  int64_t bytes = 0;      // of every datagram received
  double seconds = 0.0;   // the take's duration
  double wall_seconds = 0.0;
  // The rate the sender sent at: the bytes over the take's span (not the wait before its first
  // packet or after its last).
  double bits_per_second() const { return seconds > 0 ? 8.0 * bytes / seconds : 0.0; }
};

// Receives into `take` until the options' limits or *stop. Each malformed packet is counted,
// skipped and reported through `notes` (its reason, naming the field), never fatal.
LiveLinkInputSummary ReceiveLiveLink(LiveLinkReceiver& receiver, LiveLinkTake& take,
                                     const LiveLinkInputOptions& options,
                                     const std::atomic<bool>* stop,
                                     const std::function<void(const std::string&)>& notes = {});

}  // namespace facies
