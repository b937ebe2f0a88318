facies_add_library(NAME anim
  SOURCES
    animation_export.cc
    animation_io.cc
    arkit_retarget.cc
    key_states.cc
    life.cc
    procedural.cc
    scene.cc
    timeline.cc
    timeline_io.cc
    timeline_sampler.cc
    track.cc
  PUBLIC_DEPS facies::core facies::rig
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
