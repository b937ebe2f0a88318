// Live Link Face packets: the UDP datagrams Epic's Live Link Face app (iPhone, ARKit) sends and
// Unreal's Live Link plugin reads, one a frame. docs/formats.md ("Live Link Face packet") lays
// them out field by field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace facies {

// The values a packet carries: ARKit's 52 blendshape weights (in ARKit's order, 0..1), then the
// head's yaw, pitch and roll and each eye's (left, then right) yaw, pitch and roll (radians).
inline constexpr int kLiveLinkValueCount = 61;
inline constexpr int kLiveLinkHeadYaw = 52;      // then head pitch, head roll
inline constexpr int kLiveLinkLeftEyeYaw = 55;   // then left eye pitch, roll
inline constexpr int kLiveLinkRightEyeYaw = 58;  // then right eye pitch, roll
inline constexpr uint8_t kLiveLinkPacketVersion = 6;
// The longest device id or subject name a packet may carry (bytes); Unreal's own bound.
inline constexpr size_t kLiveLinkMaxNameBytes = 256;
// The smallest and largest packets: both names empty, both at their longest.
inline constexpr size_t kLiveLinkMinPacketBytes = 1 + 4 + 4 + 16 + 1 + 4 * kLiveLinkValueCount;
inline constexpr size_t kLiveLinkMaxPacketBytes =
    kLiveLinkMinPacketBytes + 2 * kLiveLinkMaxNameBytes;

// One frame as the packet holds it.
struct LiveLinkFrame {
  std::string device_id = "facies";  // the sender's id (the app sends a UUID)
  std::string subject = "facies";    // the subject name Unreal lists
  int32_t frame_number = 0;          // frames at the frame rate since the take started
  float sub_frame = 0.0f;            // the fraction of a frame, [0, 1)
  int32_t fps_numerator = 60;        // the frame rate numerator / denominator
  int32_t fps_denominator = 1;
  std::array<float, kLiveLinkValueCount> values{};
};

// The names of the 61 values, as the Live Link plugin names its curves ("EyeBlinkLeft", ...,
// "TongueOut", "HeadYaw", ..., "RightEyeRoll").
const std::array<std::string_view, kLiveLinkValueCount>& LiveLinkValueNames();

// The packet (big-endian fields after the one-byte version). Throws facies::Error when a name
// is longer than kLiveLinkMaxNameBytes. `out` is cleared and refilled (no allocation once it
// has grown to a packet's size).
void EncodeLiveLinkPacket(const LiveLinkFrame& frame, std::vector<uint8_t>* out);
std::vector<uint8_t> EncodeLiveLinkPacket(const LiveLinkFrame& frame);

// Reads one packet. Throws facies::Error naming the field (and its byte offset) that is out of
// bounds, of the wrong version or count, or not a finite number.
LiveLinkFrame DecodeLiveLinkPacket(std::span<const uint8_t> packet);

}  // namespace facies
