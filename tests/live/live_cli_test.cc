// facies live as a user runs it: a line on stdin streamed as Live Link packets, the errors (no
// output, a bad address, a port in use, an oversize line), and --from-livelink writing a take.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "facies/live/livelink_packet.h"
#include "live/udp_helpers.h"
#include "support/cli.h"
#include "support/test_meshes.h"

namespace facies {
namespace {

using test::Facies;
using ::testing::HasSubstr;

TEST(LiveCliTest, SaysStdinToLiveLink) {
  test::TempDir dir;
  test::UdpEndpoint unreal;
  const auto run =
      Facies("live --livelink 127.0.0.1:" + std::to_string(unreal.port()) + " --still < line.txt",
             dir, "printf 'Hello there.\\n' > line.txt;");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("Live Link to 127.0.0.1:" + std::to_string(unreal.port())));
  EXPECT_THAT(run.err, HasSubstr("line 1 (1 clause): first frame sent"));
  EXPECT_THAT(run.out, HasSubstr("Live Link packets"));
  int packets = 0;
  // facies has exited: every packet it sent is in the socket's buffer already.
  while (const auto p = unreal.Receive(200)) {
    EXPECT_NO_THROW(DecodeLiveLinkPacket(*p));
    ++packets;
  }
  EXPECT_GT(packets, 30);
}

TEST(LiveCliTest, ErrorsNameTheOption) {
  test::TempDir dir;
  auto run = Facies("live < /dev/null", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("nothing to stream to: give --livelink HOST:PORT"));
  run = Facies("live --livelink 127.0.0.1:99999 < /dev/null", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("--livelink: '127.0.0.1:99999': the port must be a number"));
  run = Facies("live --osc nowhere:9000 < /dev/null", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("not an IPv4 address"));
  // An oversize line is refused with its length; the stream goes on.
  test::UdpEndpoint unreal;
  run = Facies("live --livelink 127.0.0.1:" + std::to_string(unreal.port()) +
                   " --max-line-bytes 10 < lines.txt",
               dir, "printf 'This line is far too long.\\nShort.\\n' > lines.txt;");
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("line refused: a line of 26 bytes is longer than the limit (10"));
  EXPECT_THAT(run.out, HasSubstr("1 line;"));
}

TEST(LiveCliTest, PortInUseIsAClearError) {
  test::TempDir dir;
  test::UdpEndpoint taken;  // bound on 127.0.0.1
  const auto run =
      Facies("live --from-livelink " + std::to_string(taken.port()) + " --listen 127.0.0.1", dir);
  EXPECT_EQ(run.code, 1);
  EXPECT_THAT(run.err, HasSubstr("Live Link input 127.0.0.1:" + std::to_string(taken.port()) +
                                 ": cannot listen there: Address already in use"));
}

TEST(LiveCliTest, FromLiveLinkWritesTheTake) {
  test::TempDir dir;
  // Find a free port, then let facies have it: the sender retries until facies listens.
  int port = 0;
  {
    test::UdpEndpoint probe;
    port = probe.port();
  }
  std::atomic<bool> done{false};
  std::thread phone([port, &done] {
    test::UdpEndpoint sender;
    LiveLinkFrame frame;
    frame.subject = "iPhone";
    // Packets until facies has taken its 20 (--frames): it ignores the rest.
    for (int k = 0; !done && k < 100000; ++k) {
      frame.frame_number = k;
      frame.values[17] = 0.5f;  // JawOpen
      sender.SendTo(port, EncodeLiveLinkPacket(frame));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const auto run = Facies("live --from-livelink " + std::to_string(port) +
                              " --listen 127.0.0.1 --frames 20 -o take.json",
                          dir);
  done = true;
  phone.join();
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("received 20 frames"));
  const std::string take = test::ReadBytes(dir / "take.json");
  EXPECT_THAT(take, HasSubstr("jaw_open"));
}

}  // namespace
}  // namespace facies
