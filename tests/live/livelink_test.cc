// Live Link Face packets: facies' packets read back field by field by an independent decoder
// (from a UDP socket, as Unreal gets them), malformed packets refused naming the field, and the
// --from-livelink path: packets in, a rig pose and a take out.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>

#include "facies/core/error.h"
#include "facies/live/live_stream.h"
#include "facies/live/livelink_mapping.h"
#include "facies/live/livelink_packet.h"
#include "facies/live/livelink_take.h"
#include "facies/rig/expressions.h"
#include "live/udp_helpers.h"
#include "support/default_rig.h"

namespace facies {
namespace {

using ::testing::HasSubstr;

// The layout as docs/formats.md gives it, read without facies' decoder.
struct HandDecoded {
  uint8_t version = 0;
  std::string device_id, subject;
  int32_t frame_number = 0;
  float sub_frame = 0;
  int32_t numerator = 0, denominator = 0;
  uint8_t count = 0;
  std::vector<float> values;
  size_t size = 0;
};

uint32_t BigEndian32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
}

HandDecoded DecodeByHand(const std::vector<uint8_t>& b) {
  HandDecoded d;
  size_t at = 0;
  d.version = b.at(at++);
  const uint32_t id_length = BigEndian32(&b.at(at));
  at += 4;
  d.device_id.assign(reinterpret_cast<const char*>(&b.at(at)), id_length);
  at += id_length;
  const uint32_t name_length = BigEndian32(&b.at(at));
  at += 4;
  d.subject.assign(reinterpret_cast<const char*>(&b.at(at)), name_length);
  at += name_length;
  d.frame_number = static_cast<int32_t>(BigEndian32(&b.at(at)));
  d.sub_frame = std::bit_cast<float>(BigEndian32(&b.at(at + 4)));
  d.numerator = static_cast<int32_t>(BigEndian32(&b.at(at + 8)));
  d.denominator = static_cast<int32_t>(BigEndian32(&b.at(at + 12)));
  at += 16;
  d.count = b.at(at++);
  for (int i = 0; i < d.count; ++i, at += 4)
    d.values.push_back(std::bit_cast<float>(BigEndian32(&b.at(at))));
  d.size = at;
  return d;
}

TEST(LiveLinkPacketTest, NamesAreUnrealCurves) {
  const auto& names = LiveLinkValueNames();
  EXPECT_EQ(names[0], "EyeBlinkLeft");
  EXPECT_EQ(names[17], "JawOpen");
  EXPECT_EQ(names[51], "TongueOut");
  EXPECT_EQ(names[kLiveLinkHeadYaw], "HeadYaw");
  EXPECT_EQ(names[kLiveLinkLeftEyeYaw + 1], "LeftEyePitch");
  EXPECT_EQ(names[60], "RightEyeRoll");
}

TEST(LiveLinkPacketTest, RoundTripsAndRefusesMalformedNamingTheField) {
  LiveLinkFrame frame;
  frame.device_id = "0A1B2C3D-DEAD-BEEF-0000-123456789ABC";
  frame.subject = "iPhone";
  frame.frame_number = 1234;
  frame.sub_frame = 0.25f;
  for (int i = 0; i < kLiveLinkValueCount; ++i) frame.values[i] = 0.01f * i;
  const std::vector<uint8_t> bytes = EncodeLiveLinkPacket(frame);
  EXPECT_EQ(bytes.size(), kLiveLinkMinPacketBytes + 36 + 6);
  const LiveLinkFrame back = DecodeLiveLinkPacket(bytes);
  EXPECT_EQ(back.device_id, frame.device_id);
  EXPECT_EQ(back.subject, "iPhone");
  EXPECT_EQ(back.frame_number, 1234);
  EXPECT_EQ(back.sub_frame, 0.25f);
  EXPECT_EQ(back.values, frame.values);

  auto refused = [](std::vector<uint8_t> b) {
    try {
      DecodeLiveLinkPacket(b);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::vector<uint8_t> b = bytes;
  b[0] = 5;
  EXPECT_THAT(refused(b), HasSubstr("version (byte 0) is 5, expected 6"));
  b = bytes;
  b.resize(b.size() - 3);
  EXPECT_THAT(refused(b), HasSubstr("values at byte"));
  b = bytes;
  b[1] = 0x7f;  // the device id's length (big-endian): far past any packet
  EXPECT_THAT(refused(b), HasSubstr("device_id at byte 1"));
  b = bytes;
  b[1 + 4 + 36 + 4 + 6 + 16] = 52;  // ARKit's 52 without the rotations
  EXPECT_THAT(refused(b), HasSubstr("value_count"));
  b = bytes;
  const size_t jaw = b.size() - 4 * (kLiveLinkValueCount - 17);
  b[jaw] = 0x7f, b[jaw + 1] = 0xc0;  // a NaN
  EXPECT_THAT(refused(b), HasSubstr("value 17 (JawOpen)"));
  b = bytes;
  b.push_back(0);
  EXPECT_THAT(refused(b), HasSubstr("1 bytes after the values"));
  EXPECT_THAT(refused({}), HasSubstr("version at byte 0"));
}

// facies live's packets as a UDP listener (Unreal) gets them, decoded field by field.
TEST(LiveLinkPacketTest, StreamedPacketsDecodeFieldByField) {
  const Rig& rig = test::DefaultRig();
  test::UdpEndpoint unreal;
  LiveStreamOptions options;
  options.livelink = Endpoint{"127.0.0.1", unreal.port()};
  options.livelink_subject = "Talker";
  options.session.life = LifeOptions::Still();
  LiveStreamer streamer(rig, options);
  const LiveSummary summary = streamer.RunScripted({{0.0, "Hello, I am open."}}, 1.0);
  ASSERT_EQ(summary.frames, 61);
  ASSERT_EQ(summary.livelink_packets, 61);
  float jaw_open = 0.0f;
  for (int k = 0; k < 61; ++k) {
    const std::optional<std::vector<uint8_t>> packet = unreal.Receive();
    ASSERT_TRUE(packet) << "packet " << k;
    const HandDecoded d = DecodeByHand(*packet);
    EXPECT_EQ(d.version, 6);
    EXPECT_EQ(d.device_id, "facies");
    EXPECT_EQ(d.subject, "Talker");
    EXPECT_EQ(d.frame_number, k);
    EXPECT_EQ(d.sub_frame, 0.0f);
    EXPECT_EQ(d.numerator, 60);
    EXPECT_EQ(d.denominator, 1);
    ASSERT_EQ(d.count, 61);
    EXPECT_EQ(d.size, packet->size()) << "nothing after the values";
    for (int i = 0; i < 52; ++i) {
      EXPECT_GE(d.values[i], 0.0f);
      EXPECT_LE(d.values[i], 1.0f);
    }
    for (int i = 52; i < 61; ++i) EXPECT_LT(std::abs(d.values[i]), 1.0f) << "radians";
    jaw_open = std::max(jaw_open, d.values[17]);
  }
  EXPECT_GT(jaw_open, 0.2f) << "the jaw opens with the speech";
}

TEST(LiveLinkMappingTest, AnglesMapToTheRigsReach) {
  const Rig& rig = test::DefaultRig();
  LiveLinkMapping mapping(rig);
  RigParams pose = rig.Neutral();
  pose.values[rig.FindParam("head_yaw")] = 0.5f;
  pose.values[rig.FindParam("eye_pitch_left")] = -0.25f;
  pose.values[rig.FindParam("jaw_open")] = 0.6f;
  std::array<float, kLiveLinkValueCount> values;
  mapping.ToValues(pose, &values);
  const float yaw = rig.spec().head.max_yaw_deg * static_cast<float>(M_PI / 180.0);
  EXPECT_FLOAT_EQ(values[kLiveLinkHeadYaw], 0.5f * yaw);
  const float pitch = rig.spec().eyes.max_pitch_deg * static_cast<float>(M_PI / 180.0);
  EXPECT_FLOAT_EQ(values[kLiveLinkLeftEyeYaw + 1], -0.25f * pitch);
  EXPECT_GT(values[17], 0.3f) << "jawOpen";
  RigParams back;
  mapping.ToParams(values, &back);
  EXPECT_NEAR(back.values[rig.FindParam("head_yaw")], 0.5f, 1e-6);
  EXPECT_NEAR(back.values[rig.FindParam("eye_pitch_left")], -0.25f, 1e-6);
  EXPECT_NEAR(back.values[rig.FindParam("jaw_open")], 0.6f, 0.1f);
}

// --from-livelink: packets (as an iPhone sends them) in, the pose and the take out; a malformed
// packet among them is counted and skipped.
TEST(LiveLinkInputTest, PacketsDriveTheRig) {
  const Rig& rig = test::DefaultRig();
  LiveLinkReceiver receiver("127.0.0.1", 0);
  ASSERT_GT(receiver.port(), 0);
  test::UdpEndpoint phone;
  LiveLinkFrame frame;
  frame.device_id = "5B2D1C0E-0000-4000-8000-000000000001";
  frame.subject = "iPhone";
  for (int k = 0; k < 30; ++k) {
    frame.frame_number = 1000 + k;
    frame.values.fill(0.0f);
    frame.values[17] = 0.02f * k;                // JawOpen
    frame.values[kLiveLinkHeadYaw] = 0.01f * k;  // radians
    frame.values[kLiveLinkRightEyeYaw] = -0.005f * k;
    phone.SendTo(receiver.port(), EncodeLiveLinkPacket(frame));
    if (k == 10) phone.SendTo(receiver.port(), {6, 0, 0, 0});  // cut short
  }
  LiveLinkTake take(rig);
  LiveLinkInputOptions input;
  input.frames = 30;
  std::vector<std::string> notes;
  const LiveLinkInputSummary summary = ReceiveLiveLink(
      receiver, take, input, nullptr, [&](const std::string& n) { notes.push_back(n); });
  EXPECT_EQ(summary.frames, 30);
  EXPECT_EQ(summary.malformed, 1);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_THAT(notes[0], HasSubstr("device_id at byte 1"));
  EXPECT_NEAR(take.duration(), 29.0 / 60.0, 1e-9);
  const RigParams& last = take.last();
  const float yaw = rig.spec().head.max_yaw_deg * static_cast<float>(M_PI / 180.0);
  EXPECT_NEAR(last.values[rig.FindParam("head_yaw")], 0.29f / yaw, 1e-5);
  const float eye = rig.spec().eyes.max_yaw_deg * static_cast<float>(M_PI / 180.0);
  EXPECT_NEAR(last.values[rig.FindParam("eye_yaw_right")], -0.145f / eye, 1e-5);
  EXPECT_GT(last.values[rig.FindParam("jaw_open")], 0.3f);
  const Animation animation = take.ToAnimation();
  ASSERT_EQ(animation.timeline.layers.size(), 1u);
  bool has_jaw = false;
  for (const Track& track : animation.timeline.layers[0].tracks) {
    EXPECT_EQ(track.keys.size(), 30u) << track.name;
    has_jaw = has_jaw || track.name == "jaw_open";
  }
  EXPECT_TRUE(has_jaw);
}

TEST(LiveLinkInputTest, PortInUseIsAClearError) {
  LiveLinkReceiver first("127.0.0.1", 0);
  try {
    LiveLinkReceiver second("127.0.0.1", first.port());
    FAIL() << "a second socket on the port";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("Live Link input 127.0.0.1:" + std::to_string(first.port())));
    EXPECT_THAT(e.what(), HasSubstr("another program has the port"));
  }
}

TEST(EndpointTest, NamesTheOption) {
  EXPECT_EQ(ParseEndpoint("10.0.0.2:11111", "--livelink").port, 11111);
  EXPECT_EQ(ParseEndpoint("9000", "--osc").host, "127.0.0.1");
  EXPECT_THAT([] { ParseEndpoint("host:", "--livelink"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("--livelink: 'host:'")));
  EXPECT_THAT([] { ParseEndpoint("my.host:80", "--osc"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not an IPv4 address")));
}

}  // namespace
}  // namespace facies
