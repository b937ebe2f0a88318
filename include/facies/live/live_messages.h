// The messages of facies live's WebSocket (docs/formats.md, "Live WebSocket"), in the order a
// client gets them: a hello (JSON) naming the rig's parameters, then per frame at the session's
// frame rate a frame (JSON: the rig parameters) and its sound (binary: 16-bit PCM), plus a line
// message (JSON) when a line starts. A browser plays the sound at its timestamps and poses the
// face at the frames'.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "facies/rig/rig.h"

namespace facies {

inline constexpr int kLiveMessageVersion = 1;
// The binary audio message's first four bytes.
inline constexpr char kLiveAudioMagic[4] = {'F', 'A', 'U', 'D'};
inline constexpr size_t kLiveAudioHeaderBytes = 32;

// {"type":"hello","version":1,"fps":60,"sample_rate":22050,"params":["...",...]}
std::string LiveHelloMessage(const Rig& rig, double fps, int sample_rate);
// {"type":"line","line":N,"time":T,"text":"..."}: line N is heard from T (s).
std::string LiveLineMessage(int line, double time, std::string_view text);
// {"type":"frame","frame":K,"time":T,"line":N,"params":[...]}, in the hello's parameter order;
// `line` is the line heard (0: none). Written into *out (no allocation once it has grown).
void LiveFrameMessage(int64_t frame, double time, int line, const RigParams& params,
                      std::string* out);

// The sound of frame K: samples [first_sample, first_sample + n) of the session at sample_rate,
// so that one frame's chunk starts where the last one's ended. Little-endian: "FAUD", u32
// version, i64 frame, i64 first_sample, u32 sample_rate, u32 n, then n int16 samples.
void LiveAudioMessage(int64_t frame, int64_t first_sample, int sample_rate,
                      std::span<const float> samples, std::vector<uint8_t>* out);

struct LiveAudioChunk {
  int64_t frame = 0;
  int64_t first_sample = 0;
  int sample_rate = 0;
  std::vector<int16_t> samples;
};
// Throws facies::Error naming the field that is wrong (magic, version, size).
LiveAudioChunk DecodeLiveAudioMessage(std::span<const uint8_t> message);

}  // namespace facies
