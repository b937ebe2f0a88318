// facies live in real time, measured from the outside by a WebSocket client on loopback:
// - the latency from a line given to Say to the client's receipt of the first frame that moves
//   with it (target 50 ms), beside its floor, one clause's synthesis (and a whole line's, which
//   is what saying lines whole would cost);
// - audio and face over a 60 s session (target +-20 ms): each frame's sound as received against
//   the frame itself, their timestamps, and the frames' drift from the 60 Hz schedule;
// - the bitrate of a face sent as Live Link Face packets (61 floats at 60 Hz) against H.264 of
//   the same clip rendered (facies say to MP4, ffmpeg's x264) at two sizes.
// FACIES_LIVE_BENCH_SECONDS shortens the session (default 60).
#include <benchmark/benchmark.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "facies/live/live_messages.h"
#include "facies/live/live_stream.h"
#include "facies/live/livelink_packet.h"
#include "facies/model/ict_head.h"
#include "facies/rig/rig_spec.h"

namespace {

using namespace facies;
namespace asio = boost::asio;
namespace beast = boost::beast;
using Clock = std::chrono::steady_clock;
const std::filesystem::path kData = FACIES_TEST_DATA_DIR;

const Rig& DefaultRig() {
  static const Mesh head = LoadBuiltinHead(kData);
  static const Rig rig = Rig::Build(ReadRigSpec(kData / "rigs" / "ict_default.json"), head);
  return rig;
}

const char* const kLines[] = {
    "Hello there, how are you today?",
    "I can stream my face to Unreal, and to your browser.",
    "The weather will be warm and sunny all week, so bring a hat.",
    "Please call me back when you get home from work.",
    "We met at the museum, and walked along the river until the evening.",
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

// What the client got: per frame its receipt time and its sound's, and when each line's first
// frame came.
struct Receipts {
  std::mutex mutex;
  std::map<int, Clock::time_point> first_frame_of_line;
  std::vector<Clock::time_point> frame_at, audio_at;
  std::vector<double> frame_time, audio_time;  // the messages' timestamps (s)
};

void ReadAll(int port, Receipts* out, std::atomic<bool>* connected) {
  asio::io_context io;
  beast::websocket::stream<asio::ip::tcp::socket> ws(io);
  asio::ip::tcp::resolver resolver(io);
  asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
  ws.handshake("127.0.0.1", "/");
  *connected = true;
  beast::flat_buffer buffer;
  beast::error_code ec;
  while (true) {
    ws.read(buffer, ec);
    const Clock::time_point now = Clock::now();
    if (ec) return;
    if (ws.got_binary()) {
      const auto data = buffer.data();
      const LiveAudioChunk chunk =
          DecodeLiveAudioMessage({static_cast<const uint8_t*>(data.data()), data.size()});
      std::lock_guard lock(out->mutex);
      out->audio_at.push_back(now);
      out->audio_time.push_back(static_cast<double>(chunk.first_sample) / chunk.sample_rate);
    } else {
      const nlohmann::json j = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
      if (j["type"] == "frame") {
        std::lock_guard lock(out->mutex);
        out->frame_at.push_back(now);
        out->frame_time.push_back(j["time"].get<double>());
        const int line = j["line"];
        if (line > 0 && !out->first_frame_of_line.count(line)) out->first_frame_of_line[line] = now;
      }
    }
    buffer.consume(buffer.size());
  }
}

struct Session {
  std::unique_ptr<LiveStreamer> streamer;
  std::thread runner, reader;
  Receipts receipts;
  LiveSummary summary;
  std::atomic<bool> connected{false};

  Session() {
    LiveStreamOptions options;
    options.server = Endpoint{"127.0.0.1", 0};
    streamer = std::make_unique<LiveStreamer>(DefaultRig(), options);
    reader = std::thread(ReadAll, streamer->server_port(), &receipts, &connected);
    while (!connected || streamer->clients() == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    runner = std::thread([this] { summary = streamer->Run(); });
  }
  void Finish() {
    streamer->Stop();
    runner.join();
    streamer.reset();  // the server closes: the reader ends
    reader.join();
  }
};

// One clause synthesised and animated: the floor of the latency.
void BM_SpeakFirstClause(benchmark::State& state) {
  LiveSessionOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(SpeakClause("Hello there,", DefaultRig(), options));
}
BENCHMARK(BM_SpeakFirstClause)->Unit(benchmark::kMillisecond)->UseRealTime();

// A whole line at once: what the first frame would wait for without clauses.
void BM_SpeakWholeLine(benchmark::State& state) {
  LiveSessionOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(SpeakClause(kLines[4], DefaultRig(), options));
}
BENCHMARK(BM_SpeakWholeLine)->Unit(benchmark::kMillisecond)->UseRealTime();

// Lines given every 700 ms (each interrupting the last), the client timing each one's first
// frame. Counters in ms: the median, 90th percentile and largest latency, and the median
// first-clause synthesis.
void BM_LiveFirstFrameLatency(benchmark::State& state) {
  const Rig& rig = DefaultRig();
  (void)rig;
  for (auto _ : state) {
    Session session;
    std::vector<Clock::time_point> said;
    for (int i = 0; i < 30; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      said.push_back(Clock::now());
      session.streamer->Say(kLines[i % 5]);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    session.Finish();
    std::vector<double> latency, synthesis;
    for (size_t i = 0; i < said.size(); ++i) {
      const auto it = session.receipts.first_frame_of_line.find(static_cast<int>(i) + 1);
      if (it == session.receipts.first_frame_of_line.end()) {
        state.SkipWithError("a line's first frame never came");
        return;
      }
      latency.push_back(1e3 * std::chrono::duration<double>(it->second - said[i]).count());
    }
    for (const LiveLineReport& r : session.summary.lines)
      synthesis.push_back(1e3 * r.first_clause_seconds);
    state.counters["latency_median_ms"] = Median(latency);
    state.counters["latency_p90_ms"] = Quantile(latency, 0.9);
    state.counters["latency_max_ms"] = *std::max_element(latency.begin(), latency.end());
    state.counters["first_clause_median_ms"] = Median(synthesis);
    state.counters["lines"] = static_cast<double>(latency.size());
  }
}
BENCHMARK(BM_LiveFirstFrameLatency)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// A 60 s session in real time, a line every 3 s (some interrupting the last). Counters in ms:
// the largest and median gap between a frame's receipt and its sound's; the largest difference
// of their timestamps; the frames' receipt against the 60 Hz schedule (median and largest
// drift from it), and frames late by more than a frame.
void BM_LiveAvSync60Seconds(benchmark::State& state) {
  const char* env = std::getenv("FACIES_LIVE_BENCH_SECONDS");
  const double seconds = env ? std::atof(env) : 60.0;
  for (auto _ : state) {
    Session session;
    const Clock::time_point begin = Clock::now();
    for (int i = 0; Clock::now() - begin < std::chrono::duration<double>(seconds); ++i) {
      session.streamer->Say(kLines[i % 5]);
      std::this_thread::sleep_for(std::chrono::milliseconds(i % 4 == 3 ? 1200 : 3000));
    }
    session.Finish();
    Receipts& r = session.receipts;
    const size_t n = std::min(r.frame_at.size(), r.audio_at.size());
    std::vector<double> av, stamp, drift;
    for (size_t k = 0; k < n; ++k) {
      av.push_back(1e3 *
                   std::abs(std::chrono::duration<double>(r.audio_at[k] - r.frame_at[k]).count()));
      stamp.push_back(1e3 * std::abs(r.audio_time[k] - r.frame_time[k]));
      drift.push_back(
          1e3 * std::abs(std::chrono::duration<double>(r.frame_at[k] - r.frame_at[0]).count() -
                         r.frame_time[k]));
    }
    state.counters["frames"] = static_cast<double>(n);
    state.counters["session_s"] = n > 0 ? r.frame_time[n - 1] : 0.0;
    state.counters["av_recv_median_ms"] = Median(av);
    state.counters["av_recv_max_ms"] = av.empty() ? 0.0 : *std::max_element(av.begin(), av.end());
    state.counters["av_stamp_max_ms"] =
        stamp.empty() ? 0.0 : *std::max_element(stamp.begin(), stamp.end());
    state.counters["drift_median_ms"] = Median(drift);
    state.counters["drift_max_ms"] =
        drift.empty() ? 0.0 : *std::max_element(drift.begin(), drift.end());
    state.counters["late_frames"] = static_cast<double>(session.summary.late_frames);
    state.counters["lines"] = static_cast<double>(session.summary.lines.size());
  }
}
BENCHMARK(BM_LiveAvSync60Seconds)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// The video stream's bit rate of an MP4 (ffprobe), bit/s; 0 when it cannot be read.
double VideoBitrate(const std::filesystem::path& mp4) {
  const std::filesystem::path out = mp4.string() + ".rate";
  const std::string command =
      "ffprobe -v error -select_streams v:0 -show_entries "
      "stream=bit_rate -of csv=p=0 '" +
      mp4.string() + "' > '" + out.string() + "'";
  if (std::system(command.c_str()) != 0) return 0.0;
  std::ifstream in(out);
  double rate = 0.0;
  in >> rate;
  std::filesystem::remove(out);
  return rate;
}

// Live Link packets (61 big-endian floats and a header: facies' subject, and an iPhone's UUID
// and name) at 60 Hz against H.264 (x264 through ffmpeg, facies say's settings) of the same
// 60 fps clip rendered at 1280x720 and 640x360. Counters in kbit/s.
void BM_LiveLinkBitrateVsH264(benchmark::State& state) {
  const std::string sentence =
      "This is a sentence of about ten seconds, spoken by the built-in head, sent as numbers "
      "rather than pixels, to compare the two bit rates.";
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  for (auto _ : state) {
    LiveLinkFrame frame;
    const double facies_bits = 8.0 * EncodeLiveLinkPacket(frame).size() * 60.0;
    frame.device_id = "5B2D1C0E-1A2B-4C3D-8E9F-0123456789AB";
    frame.subject = "iPhone";
    const double iphone_bits = 8.0 * EncodeLiveLinkPacket(frame).size() * 60.0;
    state.counters["livelink_kbps"] = facies_bits / 1e3;
    state.counters["livelink_iphone_kbps"] = iphone_bits / 1e3;
    state.counters["floats_only_kbps"] = 61 * 32 * 60.0 / 1e3;
    state.counters["clip_s"] = SpeakClause(sentence, DefaultRig(), LiveSessionOptions{})->duration;
    for (const char* size : {"1280x720", "640x360"}) {
      const std::filesystem::path mp4 = dir / (std::string("facies_bench_live_") + size + ".mp4");
      const std::string command = std::string("'") + FACIES_CLI_PATH + "' say '" + sentence +
                                  "' --fps 60 --size " + size + " -o '" + mp4.string() +
                                  "' >/dev/null 2>&1";
      const int status = std::system(command.c_str());
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        state.SkipWithError("facies say failed");
        return;
      }
      const double rate = VideoBitrate(mp4);
      std::filesystem::remove(mp4);
      state.counters[std::string("h264_") + size + "_kbps"] = rate / 1e3;
      state.counters[std::string("h264_") + size + "_over_livelink"] = rate / facies_bits;
    }
  }
}
BENCHMARK(BM_LiveLinkBitrateVsH264)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
