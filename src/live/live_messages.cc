#include "facies/live/live_messages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"

namespace facies {
namespace {

void PutLittle(uint64_t v, int bytes, std::vector<uint8_t>* out) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

uint64_t GetLittle(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= uint64_t{p[i]} << (8 * i);
  return v;
}

}  // namespace

std::string LiveHelloMessage(const Rig& rig, double fps, int sample_rate) {
  nlohmann::json names = nlohmann::json::array();
  for (const RigParam& p : rig.params()) names.push_back(p.name);
  return nlohmann::json{{"type", "hello"},
                        {"version", kLiveMessageVersion},
                        {"fps", fps},
                        {"sample_rate", sample_rate},
                        {"params", std::move(names)}}
      .dump();
}

std::string LiveLineMessage(int line, double time, std::string_view text) {
  return nlohmann::json{{"type", "line"}, {"line", line}, {"time", time}, {"text", text}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void LiveFrameMessage(int64_t frame, double time, int line, const RigParams& params,
                      std::string* out) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "{\"type\":\"frame\",\"frame\":%lld,\"time\":%.6f,",
                static_cast<long long>(frame), time);
  out->assign(buffer);
  std::snprintf(buffer, sizeof buffer, "\"line\":%d,\"params\":[", line);
  out->append(buffer);
  for (size_t i = 0; i < params.values.size(); ++i) {
    // Four decimals: a thousandth of a parameter's range is below what a face shows.
    const float v = params.values[i];
    std::snprintf(buffer, sizeof buffer, i == 0 ? "%.4f" : ",%.4f", std::abs(v) < 5e-5f ? 0.0f : v);
    out->append(buffer);
  }
  out->append("]}");
}

void LiveAudioMessage(int64_t frame, int64_t first_sample, int sample_rate,
                      std::span<const float> samples, std::vector<uint8_t>* out) {
  out->clear();
  for (char c : kLiveAudioMagic) out->push_back(static_cast<uint8_t>(c));
  PutLittle(kLiveMessageVersion, 4, out);
  PutLittle(static_cast<uint64_t>(frame), 8, out);
  PutLittle(static_cast<uint64_t>(first_sample), 8, out);
  PutLittle(static_cast<uint32_t>(sample_rate), 4, out);
  PutLittle(static_cast<uint32_t>(samples.size()), 4, out);
  for (float s : samples) {
    const float clamped = std::clamp(s, -1.0f, 1.0f);
    PutLittle(static_cast<uint16_t>(static_cast<int16_t>(std::lround(clamped * 32767.0f))), 2, out);
  }
}

LiveAudioChunk DecodeLiveAudioMessage(std::span<const uint8_t> message) {
  if (message.size() < kLiveAudioHeaderBytes) {
    throw Error("live audio message: " + std::to_string(message.size()) + " bytes, the header " +
                "alone is " + std::to_string(kLiveAudioHeaderBytes));
  }
  if (std::memcmp(message.data(), kLiveAudioMagic, 4) != 0) {
    throw Error("live audio message: magic (bytes 0-3) is not \"FAUD\"");
  }
  const uint64_t version = GetLittle(message.data() + 4, 4);
  if (version != kLiveMessageVersion) {
    throw Error("live audio message: version is " + std::to_string(version) + ", expected " +
                std::to_string(kLiveMessageVersion));
  }
  LiveAudioChunk chunk;
  chunk.frame = static_cast<int64_t>(GetLittle(message.data() + 8, 8));
  chunk.first_sample = static_cast<int64_t>(GetLittle(message.data() + 16, 8));
  chunk.sample_rate = static_cast<int>(GetLittle(message.data() + 24, 4));
  const uint64_t n = GetLittle(message.data() + 28, 4);
  if (message.size() != kLiveAudioHeaderBytes + 2 * n) {
    throw Error("live audio message: sample count is " + std::to_string(n) + " (" +
                std::to_string(2 * n) + " bytes), the message has " +
                std::to_string(message.size() - kLiveAudioHeaderBytes) + " after its header");
  }
  chunk.samples.resize(n);
  for (uint64_t i = 0; i < n; ++i) {
    chunk.samples[i] =
        static_cast<int16_t>(GetLittle(message.data() + kLiveAudioHeaderBytes + 2 * i, 2));
  }
  return chunk;
}

}  // namespace facies
