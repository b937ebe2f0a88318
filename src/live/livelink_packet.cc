#include "facies/live/livelink_packet.h"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>

#include "facies/core/error.h"
#include "facies/rig/expressions.h"

namespace facies {
namespace {

void PutU32(uint32_t v, std::vector<uint8_t>* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<uint8_t>(v >> shift));
}

void PutName(std::string_view name, const char* field, std::vector<uint8_t>* out) {
  if (name.size() > kLiveLinkMaxNameBytes) {
    throw Error(std::string("Live Link packet: ") + field + " is " + std::to_string(name.size()) +
                " bytes long, at most " + std::to_string(kLiveLinkMaxNameBytes) + " allowed");
  }
  PutU32(static_cast<uint32_t>(name.size()), out);
  for (char c : name) out->push_back(static_cast<uint8_t>(c));
}

// Reads the packet front to back; each read names its field when the packet is too short.
class PacketReader {
 public:
  explicit PacketReader(std::span<const uint8_t> bytes) : bytes_(bytes) {}
  size_t offset() const { return offset_; }
  size_t left() const { return bytes_.size() - offset_; }
  const uint8_t* Take(size_t n, const char* field) {
    if (left() < n) {
      throw Error("Live Link packet: " + std::string(field) + " at byte " +
                  std::to_string(offset_) + " needs " + std::to_string(n) + " bytes, the packet " +
                  "has " + std::to_string(left()) + " left (" + std::to_string(bytes_.size()) +
                  " bytes in all)");
    }
    const uint8_t* p = bytes_.data() + offset_;
    offset_ += n;
    return p;
  }
  uint32_t U32(const char* field) {
    const uint8_t* p = Take(4, field);
    return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
  }
  float F32(const char* field) { return std::bit_cast<float>(U32(field)); }
  std::string Name(const char* field) {
    const size_t at = offset_;
    const uint32_t length = U32(field);
    if (length > kLiveLinkMaxNameBytes) {
      throw Error("Live Link packet: " + std::string(field) + " at byte " + std::to_string(at) +
                  " is " + std::to_string(length) + " bytes long, at most " +
                  std::to_string(kLiveLinkMaxNameBytes) + " allowed");
    }
    const uint8_t* p = Take(length, field);
    return std::string(reinterpret_cast<const char*>(p), length);
  }

 private:
  std::span<const uint8_t> bytes_;
  size_t offset_ = 0;
};

}  // namespace

const std::array<std::string_view, kLiveLinkValueCount>& LiveLinkValueNames() {
  // ARKit's names with a capital first letter (Unreal's EARFaceBlendShape), then the rotations.
  static const std::array<std::string, kLiveLinkValueCount> storage = [] {
    std::array<std::string, kLiveLinkValueCount> names;
    const std::vector<std::string>& arkit = ArkitBlendshapeNames();
    for (size_t i = 0; i < arkit.size(); ++i) {
      names[i] = arkit[i];
      names[i][0] = static_cast<char>(std::toupper(static_cast<unsigned char>(names[i][0])));
    }
    const char* rotations[] = {"HeadYaw",     "HeadPitch",     "HeadRoll",
                               "LeftEyeYaw",  "LeftEyePitch",  "LeftEyeRoll",
                               "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};
    for (int i = 0; i < 9; ++i) names[kLiveLinkHeadYaw + i] = rotations[i];
    return names;
  }();
  static const std::array<std::string_view, kLiveLinkValueCount> views = [] {
    std::array<std::string_view, kLiveLinkValueCount> out;
    for (int i = 0; i < kLiveLinkValueCount; ++i) out[i] = storage[i];
    return out;
  }();
  return views;
}

void EncodeLiveLinkPacket(const LiveLinkFrame& frame, std::vector<uint8_t>* out) {
  out->clear();
  out->push_back(kLiveLinkPacketVersion);
  PutName(frame.device_id, "device_id", out);
  PutName(frame.subject, "subject", out);
  PutU32(static_cast<uint32_t>(frame.frame_number), out);
  PutU32(std::bit_cast<uint32_t>(frame.sub_frame), out);
  PutU32(static_cast<uint32_t>(frame.fps_numerator), out);
  PutU32(static_cast<uint32_t>(frame.fps_denominator), out);
  out->push_back(static_cast<uint8_t>(kLiveLinkValueCount));
  for (float v : frame.values) PutU32(std::bit_cast<uint32_t>(v), out);
}

std::vector<uint8_t> EncodeLiveLinkPacket(const LiveLinkFrame& frame) {
  std::vector<uint8_t> out;
  out.reserve(kLiveLinkMinPacketBytes + frame.device_id.size() + frame.subject.size());
  EncodeLiveLinkPacket(frame, &out);
  return out;
}

LiveLinkFrame DecodeLiveLinkPacket(std::span<const uint8_t> packet) {
  if (packet.size() > kLiveLinkMaxPacketBytes) {
    throw Error("Live Link packet: " + std::to_string(packet.size()) + " bytes, at most " +
                std::to_string(kLiveLinkMaxPacketBytes) + " expected");
  }
  PacketReader in(packet);
  const uint8_t version = *in.Take(1, "version");
  if (version != kLiveLinkPacketVersion) {
    throw Error("Live Link packet: version (byte 0) is " + std::to_string(version) + ", expected " +
                std::to_string(kLiveLinkPacketVersion));
  }
  LiveLinkFrame frame;
  frame.device_id = in.Name("device_id");
  frame.subject = in.Name("subject");
  frame.frame_number = static_cast<int32_t>(in.U32("frame_number"));
  const size_t sub_frame_at = in.offset();
  frame.sub_frame = in.F32("sub_frame");
  if (!std::isfinite(frame.sub_frame)) {
    throw Error("Live Link packet: sub_frame at byte " + std::to_string(sub_frame_at) +
                " is not a finite number");
  }
  frame.fps_numerator = static_cast<int32_t>(in.U32("fps_numerator"));
  frame.fps_denominator = static_cast<int32_t>(in.U32("fps_denominator"));
  if (frame.fps_numerator <= 0 || frame.fps_denominator <= 0) {
    throw Error("Live Link packet: frame rate " + std::to_string(frame.fps_numerator) + "/" +
                std::to_string(frame.fps_denominator) + " (fps_numerator, fps_denominator) " +
                "must be positive");
  }
  const size_t count_at = in.offset();
  const uint8_t count = *in.Take(1, "value_count");
  if (count != kLiveLinkValueCount) {
    throw Error("Live Link packet: value_count at byte " + std::to_string(count_at) + " is " +
                std::to_string(count) + ", expected " + std::to_string(kLiveLinkValueCount));
  }
  const std::array<std::string_view, kLiveLinkValueCount>& names = LiveLinkValueNames();
  for (int i = 0; i < kLiveLinkValueCount; ++i) {
    const size_t at = in.offset();
    const float v = in.F32("values");
    if (!std::isfinite(v)) {
      throw Error("Live Link packet: value " + std::to_string(i) + " (" + std::string(names[i]) +
                  ") at byte " + std::to_string(at) + " is not a finite number");
    }
    frame.values[i] = v;
  }
  if (in.left() != 0) {
    throw Error("Live Link packet: " + std::to_string(in.left()) + " bytes after the values " +
                "(byte " + std::to_string(in.offset()) + " of " + std::to_string(packet.size()) +
                ")");
  }
  return frame;
}

}  // namespace facies
