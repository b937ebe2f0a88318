#include "frame_timeline.h"

#include <algorithm>

#include "facies/core/limits.h"

namespace facies::internal {

Timeline FrameTimeline(const Rig& rig, const std::vector<std::vector<float>>& values, double fps) {
  Timeline timeline;
  timeline.fps = std::clamp(fps, limits::kMinFps, limits::kMaxFps);
  timeline.duration = values.empty() ? 0.0 : (values.size() - 1) / fps;
  Layer layer;
  layer.name = "mocap";
  for (size_t p = 0; p < rig.params().size(); ++p) {
    bool moves = false;
    for (const std::vector<float>& frame : values) moves = moves || frame[p] != 0.0f;
    if (!moves) continue;
    Track track;
    track.name = rig.params()[p].name;
    track.keys.reserve(values.size());
    for (size_t f = 0; f < values.size(); ++f) track.keys.push_back(MakeKey(f / fps, values[f][p]));
    layer.tracks.push_back(std::move(track));
  }
  timeline.layers.push_back(std::move(layer));
  return timeline;
}

}  // namespace facies::internal
