// A talking head for an engine: a sentence said with a smile, as a GLB with ARKit's 52 morph
// targets and their weights, and the voice beside it as a WAV.
#include <cstdio>

#include "facies/model/ict_head.h"
#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"
#include "facies/speech/speak.h"
#include "facies/speech/speech_formats.h"

int main() {
  const facies::Rig rig = facies::Rig::Build(facies::DefaultRigSpec(), facies::LoadBuiltinHead());
  facies::SpeakOptions speak;
  speak.emotions = {{"happiness", 0.4f}};
  const facies::SpokenAnimation spoken = facies::Speak("Hello, nice to meet you.", rig, speak);
  facies::AnimationWriteOptions write;
  write.targets = "arkit";
  const facies::AnimationWriteSummary summary = facies::WriteAnimation(
      spoken.ToAnimation(), rig, "hello.glb", write, facies::SpeechAnimationFormats());
  for (const auto& file : summary.files) std::printf("wrote %s\n", file.c_str());
  std::printf("%s\n", summary.description.c_str());
}
