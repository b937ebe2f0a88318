// facies live's outputs as their clients get them: a WebSocket client receives the hello, then
// every frame's parameters and sound in order over a 60 s scripted session with no gap; OSC (VMC)
// bundles decoded by liblo's server side; lines and bodies refused with their reason.
#include "facies/live/live_stream.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <lo/lo.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

#include "facies/core/error.h"
#include "facies/live/live_messages.h"
#include "support/default_rig.h"

namespace facies {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using ::testing::HasSubstr;

struct Received {
  bool binary = false;
  std::string text;
  std::vector<uint8_t> bytes;
};

// Connects to the streamer's server and reads every message until the server closes.
class WsClient {
 public:
  explicit WsClient(int port) : ws_(io_) {
    asio::ip::tcp::resolver resolver(io_);
    asio::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/");
  }
  void ReadAll(std::vector<Received>* out) {
    beast::flat_buffer buffer;
    beast::error_code ec;
    while (true) {
      ws_.read(buffer, ec);
      if (ec) return;
      Received r;
      r.binary = ws_.got_binary();
      if (r.binary) {
        const auto data = buffer.data();
        const uint8_t* p = static_cast<const uint8_t*>(data.data());
        r.bytes.assign(p, p + data.size());
      } else {
        r.text = beast::buffers_to_string(buffer.data());
      }
      buffer.consume(buffer.size());
      out->push_back(std::move(r));
    }
  }
  void Send(const std::string& text) { ws_.write(asio::buffer(text)); }

 private:
  asio::io_context io_;
  websocket::stream<asio::ip::tcp::socket> ws_;
};

// Waits until the server has the client (a bound on a hang, not a timing assertion).
void AwaitClients(const LiveStreamer& streamer, size_t n) {
  for (int i = 0; i < 5000 && streamer.clients() < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(streamer.clients(), n);
}

TEST(LiveStreamTest, WebSocketGetsEveryFrameAndItsSoundInOrderFor60Seconds) {
  const Rig& rig = test::DefaultRig();
  LiveStreamOptions options;
  options.server = Endpoint{"127.0.0.1", 0};
  std::vector<Received> messages;
  LiveSummary summary;
  {
    auto streamer = std::make_unique<LiveStreamer>(rig, options);
    ASSERT_GT(streamer->server_port(), 0);
    WsClient client(streamer->server_port());
    AwaitClients(*streamer, 1);
    std::thread reader([&] { client.ReadAll(&messages); });
    // A line every 5 s, two of them interrupted by another 1 s in (barge-in).
    std::vector<std::pair<double, std::string>> script;
    for (int i = 0; i < 12; ++i) {
      script.push_back({5.0 * i, "Line " + std::to_string(i + 1) + ", said over the network."});
    }
    script.push_back({11.0, "A barge in, this one."});
    script.push_back({41.0, "And another."});
    summary = streamer->RunScripted(script, 60.0);
    // The server writes what is queued and closes as the streamer goes; the reader then ends.
    streamer.reset();
    reader.join();
  }
  ASSERT_EQ(summary.frames, 3601);
  ASSERT_EQ(summary.lines.size(), 14u);
  ASSERT_GT(messages.size(), 2u);
  ASSERT_FALSE(messages[0].binary);
  const nlohmann::json hello = nlohmann::json::parse(messages[0].text);
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["fps"], 60.0);
  const int rate = hello["sample_rate"];
  EXPECT_EQ(rate, 22050);
  EXPECT_EQ(hello["params"].size(), rig.params().size());

  int64_t next_frame = 0, next_sample = 0;
  int lines = 0, last_line = 0;
  double sound_energy = 0.0;
  for (size_t i = 1; i < messages.size(); ++i) {
    const Received& m = messages[i];
    if (m.binary) {
      const LiveAudioChunk chunk = DecodeLiveAudioMessage(m.bytes);
      ASSERT_EQ(chunk.frame, next_frame - 1) << "the sound follows its frame";
      ASSERT_EQ(chunk.first_sample, next_sample) << "no gap in the sound at frame " << chunk.frame;
      ASSERT_EQ(chunk.sample_rate, rate);
      ASSERT_NEAR(static_cast<double>(chunk.samples.size()), rate / 60.0, 1.0);
      next_sample += static_cast<int64_t>(chunk.samples.size());
      for (int16_t s : chunk.samples) sound_energy += std::abs(s);
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(m.text);
    if (j["type"] == "line") {
      ++lines;
      EXPECT_GT(j["line"].get<int>(), last_line);
      last_line = j["line"];
      continue;
    }
    ASSERT_EQ(j["type"], "frame");
    ASSERT_EQ(j["frame"].get<int64_t>(), next_frame) << "no gap in the frames";
    EXPECT_NEAR(j["time"].get<double>(), next_frame / 60.0, 1e-6);
    ASSERT_EQ(j["params"].size(), rig.params().size());
    ++next_frame;
  }
  EXPECT_EQ(next_frame, 3601);
  EXPECT_EQ(next_sample, std::llround(3601 * rate / 60.0));
  EXPECT_EQ(lines, 14);
  EXPECT_GT(sound_energy, 0.0);
  EXPECT_EQ(summary.audio_samples, next_sample);
}

TEST(LiveStreamTest, LinesComeOverTheWebSocketAndPostSay) {
  const Rig& rig = test::DefaultRig();
  LiveStreamOptions options;
  options.server = Endpoint{"127.0.0.1", 0};
  options.max_line_bytes = 50;
  LiveStreamer streamer(rig, options);
  WsClient client(streamer.server_port());
  AwaitClients(streamer, 1);
  client.Send("Over the socket.");
  // POST /say: accepted, refused (too long), and a foreign Origin refused.
  auto post = [&](const std::string& body, const std::string& origin) {
    asio::io_context io;
    beast::tcp_stream stream(io);
    asio::ip::tcp::resolver resolver(io);
    stream.connect(resolver.resolve("127.0.0.1", std::to_string(streamer.server_port())));
    http::request<http::string_body> request{http::verb::post, "/say", 11};
    request.set(http::field::host, "127.0.0.1");
    if (!origin.empty()) request.set(http::field::origin, origin);
    request.body() = body;
    request.prepare_payload();
    http::write(stream, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    beast::error_code ec;
    http::read(stream, buffer, response, ec);
    return std::make_pair(response.result_int(), response.body());
  };
  EXPECT_EQ(post("Over HTTP.", "").first, 202);
  const auto [long_status, long_body] = post(std::string(80, 'a'), "");
  EXPECT_EQ(long_status, 413);
  EXPECT_THAT(long_body, HasSubstr("longer than 50 bytes"));
  EXPECT_EQ(post("Hi.", "http://evil.example").first, 403);
  EXPECT_EQ(post("Hi.", "http://localhost:8420").first, 202);
  EXPECT_EQ(post("   ", "").first, 400);
  // A WebSocket opened by a page of this machine (the studio's, http://127.0.0.1:<its port>) is
  // let in; one from another site, or a name that only begins like a loopback one, is refused.
  auto upgrade = [&](const std::string& origin) {
    asio::io_context io;
    websocket::stream<beast::tcp_stream> ws(io);
    asio::ip::tcp::resolver resolver(io);
    ws.next_layer().connect(resolver.resolve("127.0.0.1", std::to_string(streamer.server_port())));
    ws.set_option(websocket::stream_base::decorator(
        [origin](websocket::request_type& request) { request.set(http::field::origin, origin); }));
    websocket::response_type response;
    beast::error_code ec;
    ws.handshake(response, "127.0.0.1:" + std::to_string(streamer.server_port()), "/", ec);
    if (!ec) return std::string("accepted");
    return ec == websocket::error::upgrade_declined ? std::string("declined") : ec.message();
  };
  EXPECT_EQ(upgrade("http://127.0.0.1:8421"), "accepted");
  EXPECT_EQ(upgrade("http://localhost:8421"), "accepted");
  EXPECT_EQ(upgrade("http://evil.example"), "declined");
  EXPECT_EQ(upgrade("http://127.0.0.1.evil.example"), "declined");
  EXPECT_EQ(upgrade("http://localhost.evil.example:8421"), "declined");
  EXPECT_EQ(upgrade("null"), "declined");  // a sandboxed frame of any site
  EXPECT_EQ(post("Hi.", "http://127.0.0.1.evil.example").first, 403);
  // The lines said (the WebSocket's first: it was sent before the posts).
  streamer.Close();
  const LiveSummary summary = streamer.Run();
  ASSERT_EQ(summary.lines.size(), 3u);
  EXPECT_EQ(summary.lines[0].text, "Over the socket.");
  EXPECT_EQ(summary.lines[2].text, "Hi.");
  for (const LiveLineReport& line : summary.lines) {
    EXPECT_GE(line.first_frame_sent, line.received);
    EXPECT_GT(line.duration, 0.0);
  }
}

TEST(LiveStreamTest, PortInUseAndBadOptionsAreClearErrors) {
  const Rig& rig = test::DefaultRig();
  LiveStreamOptions options;
  options.server = Endpoint{"127.0.0.1", 0};
  LiveStreamer first(rig, options);
  options.server->port = first.server_port();
  try {
    LiveStreamer second(rig, options);
    FAIL() << "two servers on one port";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("live server 127.0.0.1:" + std::to_string(first.server_port())));
    EXPECT_THAT(e.what(), HasSubstr("another program has the port"));
  }
  LiveStreamOptions bad;
  bad.fps = 0.5;
  EXPECT_THAT([&] { LiveStreamer s(rig, bad); },
              ::testing::ThrowsMessage<Error>(HasSubstr("fps is 0.5")));
  LiveStreamer plain(rig, LiveStreamOptions{});
  EXPECT_THAT(plain.Say(std::string(3000, 'a')), HasSubstr("3000 bytes is longer than the limit"));
}

// --queue: a line waits for the one heard to end instead of interrupting it.
TEST(LiveStreamTest, WithoutBargeInLinesWaitTheirTurn) {
  const Rig& rig = test::DefaultRig();
  LiveStreamOptions options;
  options.barge_in = false;
  LiveStreamer streamer(rig, options);
  const LiveSummary summary = streamer.RunScripted(
      {{0.0, "First, in two clauses."}, {0.1, "Second."}, {0.1, "Third."}}, 6.0);
  ASSERT_EQ(summary.lines.size(), 3u);
  for (size_t i = 1; i < summary.lines.size(); ++i) {
    const LiveLineReport& before = summary.lines[i - 1];
    EXPECT_GE(summary.lines[i].heard_from, before.heard_from + before.duration - 1e-9)
        << "line " << i + 1 << " cut line " << i;
  }
  EXPECT_EQ(summary.lines[0].clauses, 2);
}

struct OscLog {
  std::vector<std::string> paths;
  std::vector<std::pair<std::string, float>> blends;
  std::vector<std::vector<float>> heads;
  std::vector<std::string> head_names;
};

// liblo's arguments point into the message at OSC's 4-byte alignment, short of lo_arg's 8: they
// are read as bytes, not through the union's members.
float OscFloat(const lo_arg* arg) {
  float f;
  std::memcpy(&f, arg, sizeof f);
  return f;
}
const char* OscString(const lo_arg* arg) { return reinterpret_cast<const char*>(arg); }

int OnOsc(const char* path, const char* types, lo_arg** argv, int argc, lo_message, void* data) {
  OscLog& log = *static_cast<OscLog*>(data);
  log.paths.push_back(path);
  const std::string p = path;
  if (p == "/VMC/Ext/Blend/Val" && std::string(types) == "sf") {
    log.blends.push_back({OscString(argv[0]), OscFloat(argv[1])});
  } else if (p == "/VMC/Ext/Bone/Pos" && argc == 8 && types[0] == 's') {
    log.head_names.push_back(OscString(argv[0]));
    std::vector<float> v;
    for (int i = 1; i < 8; ++i) v.push_back(OscFloat(argv[i]));
    log.heads.push_back(v);
  }
  return 0;
}

TEST(LiveStreamTest, VmcOverOscDecodesWithLiblo) {
  const Rig& rig = test::DefaultRig();
  lo_server server = lo_server_new_with_proto(nullptr, LO_UDP, nullptr);
  ASSERT_NE(server, nullptr);
  OscLog log;
  lo_server_add_method(server, nullptr, nullptr, OnOsc, &log);
  LiveStreamOptions options;
  options.osc = Endpoint{"127.0.0.1", lo_server_get_port(server)};
  LiveStreamer streamer(rig, options);
  const LiveSummary summary = streamer.RunScripted({{0.0, "Open wide."}}, 0.5);
  ASSERT_EQ(summary.osc_bundles, 31);
  // Each bundle: OK, T, 52 blend values, Apply, the head (55 + 1 messages).
  for (int i = 0; i < 5000 && log.heads.size() < 31; ++i) lo_server_recv_noblock(server, 1);
  lo_server_free(server);
  ASSERT_EQ(log.heads.size(), 31u);
  ASSERT_EQ(log.blends.size(), 31u * 52u);
  EXPECT_EQ(log.paths[0], "/VMC/Ext/OK");
  EXPECT_EQ(log.paths[1], "/VMC/Ext/T");
  EXPECT_EQ(log.paths[2], "/VMC/Ext/Blend/Val");
  EXPECT_EQ(log.paths[54], "/VMC/Ext/Blend/Apply");
  EXPECT_EQ(log.paths[55], "/VMC/Ext/Bone/Pos");
  EXPECT_EQ(log.blends[0].first, "EyeBlinkLeft");
  EXPECT_EQ(log.blends[17].first, "JawOpen");
  float jaw = 0.0f;
  for (size_t i = 0; i < log.blends.size(); ++i) {
    EXPECT_GE(log.blends[i].second, 0.0f);
    EXPECT_LE(log.blends[i].second, 1.0f);
    if (log.blends[i].first == "JawOpen") jaw = std::max(jaw, log.blends[i].second);
  }
  EXPECT_GT(jaw, 0.2f);
  for (size_t i = 0; i < log.heads.size(); ++i) {
    EXPECT_EQ(log.head_names[i], "Head");
    const std::vector<float>& h = log.heads[i];
    EXPECT_EQ(h[0], 0.0f);
    const float norm = std::sqrt(h[3] * h[3] + h[4] * h[4] + h[5] * h[5] + h[6] * h[6]);
    EXPECT_NEAR(norm, 1.0f, 1e-5f) << "a unit quaternion";
  }
}

}  // namespace
}  // namespace facies
