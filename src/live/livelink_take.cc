#include "facies/live/livelink_take.h"

#include <chrono>

#include "facies/anim/track.h"
#include "facies/core/error.h"

namespace facies {

LiveLinkTake::LiveLinkTake(const Rig& rig) : rig_(&rig), mapping_(rig), last_(rig.Neutral()) {}

void LiveLinkTake::Add(const LiveLinkFrame& frame) {
  mapping_.ToParams(frame.values, &last_);
  const double frame_seconds =
      static_cast<double>(frame.fps_denominator) / static_cast<double>(frame.fps_numerator);
  double t = 0.0;
  if (times_.empty()) {
    first_frame_number_ = frame.frame_number;
    frame_seconds_ = frame_seconds;
  } else {
    t = (static_cast<double>(frame.frame_number) - static_cast<double>(first_frame_number_) +
         frame.sub_frame) *
        frame_seconds_;
    if (!(t > times_.back())) t = times_.back() + frame_seconds_;
  }
  times_.push_back(t);
  poses_.push_back(last_.values);
}

Animation LiveLinkTake::ToAnimation() const {
  Animation animation;
  Timeline& timeline = animation.timeline;
  timeline.duration = duration();
  timeline.fps = 1.0 / frame_seconds_;
  Layer layer{"livelink", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  const std::vector<RigParam>& params = rig_->params();
  for (size_t p = 0; p < params.size(); ++p) {
    bool moves = false;
    for (const std::vector<float>& pose : poses_) moves = moves || std::abs(pose[p]) > 1e-5f;
    if (!moves) continue;
    Track track{params[p].name, {}};
    track.keys.reserve(times_.size());
    for (size_t f = 0; f < times_.size(); ++f)
      track.keys.push_back(MakeKey(times_[f], poses_[f][p]));
    layer.tracks.push_back(std::move(track));
  }
  timeline.layers.push_back(std::move(layer));
  return animation;
}

void LiveLinkInputOptions::Check() const {
  if (frames < 0) throw Error("Live Link input: frames is negative");
  if (!(seconds >= 0.0)) throw Error("Live Link input: seconds must be 0 or more");
  if (!(idle_seconds >= 0.0)) throw Error("Live Link input: idle_seconds must be 0 or more");
}

LiveLinkInputSummary ReceiveLiveLink(LiveLinkReceiver& receiver, LiveLinkTake& take,
                                     const LiveLinkInputOptions& options,
                                     const std::atomic<bool>* stop,
                                     const std::function<void(const std::string&)>& notes) {
  options.Check();
  using Clock = std::chrono::steady_clock;
  const Clock::time_point begin = Clock::now();
  Clock::time_point last_packet = begin;
  const int64_t malformed_before = receiver.malformed();
  const int64_t bytes_before = receiver.bytes();
  LiveLinkInputSummary summary;
  std::string error;
  while (stop == nullptr || !*stop) {
    if (options.frames > 0 && summary.frames >= options.frames) break;
    if (options.seconds > 0.0 && take.duration() >= options.seconds) break;
    if (options.idle_seconds > 0.0 && summary.frames > 0 &&
        std::chrono::duration<double>(Clock::now() - last_packet).count() > options.idle_seconds)
      break;
    // A short wait, so that a stop is seen within a tenth of a second.
    std::optional<LiveLinkFrame> frame = receiver.Receive(0.1, &error);
    if (frame) {
      take.Add(*frame);
      ++summary.frames;
      last_packet = Clock::now();
    } else if (!error.empty()) {
      last_packet = Clock::now();
      if (notes) {
        notes("packet " + std::to_string(receiver.received()) + " skipped: " + error);
      }
    }
  }
  summary.malformed = receiver.malformed() - malformed_before;
  summary.bytes = receiver.bytes() - bytes_before;
  summary.seconds = take.duration();
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  return summary;
}

}  // namespace facies
