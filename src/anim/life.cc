#include "facies/anim/life.h"

#include <utility>

namespace facies {

Layer MakeLifeLayer(double duration, const LifeOptions& options) {
  Layer life{"life", LayerMode::kAdditive, 1.0f, {}, {}, {}};
  if (options.blinks) life.tracks.push_back(MakeBlinkTrack(duration, *options.blinks));
  if (options.saccades) {
    for (Track& track : MakeSaccadeTracks(duration, *options.saccades))
      life.tracks.push_back(std::move(track));
  }
  if (options.idle) {
    for (Track& track : MakeIdleHeadTracks(duration, *options.idle))
      life.tracks.push_back(std::move(track));
  }
  return life;
}

}  // namespace facies
