facies_add_library(NAME speech
  SOURCES
    alignment.cc
    audio.cc
    coarticulation.cc
    dialog_lm.cc
    dialogue_table.cc
    mfcc.cc
    mouth_cues.cc
    pauses.cc
    recognizer.cc
    speak.cc
    speech_formats.cc
    spoken_scene.cc
    ssml.cc
    synthesizer.cc
    visemes.cc
  PUBLIC_DEPS facies::core facies::rig facies::anim Eigen3::Eigen
  PRIVATE_DEPS $<BUILD_INTERFACE:facies_internal> nlohmann_json::nlohmann_json PkgConfig::ESPEAK PkgConfig::SNDFILE PkgConfig::SAMPLERATE
    PkgConfig::POCKETSPHINX)
