// The C++ side of the Python package's bit-for-bit tests (tests/python): the same library calls
// made without Python, their float32 results written raw (little-endian) for pytest to compare.
//   python_reference deform PARAMS.f32 OUT.f32     the default rig on the built-in head
//   python_reference sample TIMELINE.json FPS OUT.f32
//   python_reference speak TEXT VOICE AUDIO.f32 PARAMS.f32   the audio and its timeline at 30 fps
//   python_reference time_deform PARAMS.f32 REPEATS  median seconds of one Deform, printed
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "facies/anim/timeline_io.h"
#include "facies/anim/timeline_sampler.h"
#include "facies/core/error.h"
#include "facies/model/ict_head.h"
#include "facies/rig/rig.h"
#include "facies/rig/rig_spec.h"
#if FACIES_WITH_SPEECH
#include "facies/speech/speak.h"
#endif

namespace {

using namespace facies;

std::vector<float> ReadFloats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<float> values(bytes.size() / sizeof(float));
  std::copy(bytes.begin(), bytes.begin() + values.size() * sizeof(float),
            reinterpret_cast<char*>(values.data()));
  return values;
}

void WriteFloats(const std::string& path, const float* data, size_t count) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(count * sizeof(float)));
}

Rig DefaultRig() { return Rig::Build(DefaultRigSpec(), LoadBuiltinHead()); }

void WriteFrames(const std::string& path, const std::vector<RigParams>& frames) {
  std::vector<float> flat;
  for (const RigParams& frame : frames) {
    flat.insert(flat.end(), frame.values.begin(), frame.values.end());
  }
  WriteFloats(path, flat.data(), flat.size());
}

int Run(const std::vector<std::string>& args) {
  if (args.size() == 3 && args[0] == "deform") {
    const Rig rig = DefaultRig();
    const RigParams params{ReadFloats(args[1])};
    Positions positions;
    rig.Deform(params, &positions);
    WriteFloats(args[2], positions.data(), positions.size());
    return 0;
  }
  if (args.size() == 4 && args[0] == "sample") {
    const Rig rig = DefaultRig();
    const TimelineSampler sampler(ReadTimeline(args[1]), rig);
    WriteFrames(args[3], sampler.SampleFrames(std::stod(args[2])));
    return 0;
  }
  if (args.size() == 3 && args[0] == "time_deform") {
    const Rig rig = DefaultRig();
    const RigParams params{ReadFloats(args[1])};
    Positions positions;
    rig.Deform(params, &positions);
    std::vector<double> seconds;
    const int repeats = std::stoi(args[2]);
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      rig.Deform(params, &positions);
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
    std::printf("%.9g\n", seconds[seconds.size() / 2]);
    return 0;
  }
#if FACIES_WITH_SPEECH
  if (args.size() == 5 && args[0] == "speak") {
    const Rig rig = DefaultRig();
    SpeakOptions options;
    options.synthesis.voice = args[2];
    const SpokenAnimation said = Speak(args[1], rig, options);
    WriteFloats(args[3], said.utterance.audio.samples.data(), said.utterance.audio.samples.size());
    WriteFrames(args[4], TimelineSampler(said.timeline, rig).SampleFrames(30.0));
    return 0;
  }
#endif
  std::cerr << "usage: python_reference deform|sample|speak|time_deform ...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const facies::Error& e) {
    std::cerr << "python_reference: " << e.what() << "\n";
    return 1;
  }
}
