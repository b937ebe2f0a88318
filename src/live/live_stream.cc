#include "facies/live/live_stream.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <thread>

#include "facies/core/error.h"
#include "facies/core/limits.h"
#include "facies/live/live_messages.h"
#include "facies/live/livelink_mapping.h"
#include "udp_sender.h"
#include "vmc_sender.h"
#include "websocket_server.h"

namespace facies {
namespace {

using Clock = std::chrono::steady_clock;

bool IsSsml(std::string_view line) {
  const size_t begin = line.find_first_not_of(" \t");
  return begin != std::string_view::npos && line.substr(begin, 6) == "<speak";
}

// The clauses a line is said in: an SSML document is said whole (its markup would not survive
// a cut), text a clause at a time.
std::vector<std::string> ClausesOf(const std::string& line) {
  if (IsSsml(line)) return {line};
  return SplitClauses(line);
}

}  // namespace

void LiveStreamOptions::Check() const {
  session.Check();
  if (!(fps >= 1.0 && fps <= 240.0))
    throw Error("live: fps is " + std::to_string(fps) + ", expected 1 to 240");
  if (!(look_ahead_seconds >= 0.0 && look_ahead_seconds <= 60.0)) {
    throw Error("live: look_ahead_seconds is " + std::to_string(look_ahead_seconds) +
                ", expected 0 to 60");
  }
  if (max_line_bytes < 1 || max_line_bytes > 20000) {
    throw Error("live: max_line_bytes is " + std::to_string(max_line_bytes) +
                ", expected 1 to 20000 (Speak's limit)");
  }
  if (livelink_subject.size() > kLiveLinkMaxNameBytes) {
    throw Error("live: livelink_subject is " + std::to_string(livelink_subject.size()) +
                " bytes, at most " + std::to_string(kLiveLinkMaxNameBytes));
  }
}

struct LiveStreamer::Impl {
  const Rig* rig;
  LiveStreamOptions options;
  LiveSession session;
  LiveLinkMapping mapping;
  std::unique_ptr<live_internal::UdpSender> livelink;
  std::unique_ptr<live_internal::VmcSender> osc;
  Clock::time_point t0 = Clock::now();

  // Lines waiting to be said, and what the synthesis thread hands the frame thread.
  struct Incoming {
    std::string text;
    double received = 0.0;  // s since t0
  };
  struct Event {
    std::shared_ptr<const LiveClause> clause;
    bool starts_line = false;
    int clauses = 0;
    Incoming line;
    double synthesis_seconds = 0.0;
  };
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<Incoming> incoming;
  std::deque<Event> events;
  std::vector<std::string> refused;
  bool closed = false;
  std::atomic<bool> stopped{false};
  // The frame thread's view for the synthesis thread: the session time and when the queued
  // clauses end.
  double now = 0.0, queued_until = 0.0;
  bool synthesizing = false;

  // The frame loop's own state.
  RigParams params;
  std::array<float, kLiveLinkValueCount> values{};
  LiveLinkFrame packet_frame;
  std::vector<uint8_t> packet, audio_message;
  std::vector<float> sound;
  std::string frame_message;
  LiveSummary summary;
  std::vector<int> open_reports;  // lines whose first frame is yet to be sent
  // Last, so that it goes first: its I/O thread calls Accept, which uses the members above.
  std::unique_ptr<live_internal::WebSocketServer> server;

  Impl(const Rig& r, const LiveStreamOptions& o)
      : rig(&r), options((o.Check(), o)), session(r, o.session), mapping(r) {
    if (options.livelink) {
      livelink = std::make_unique<live_internal::UdpSender>(*options.livelink, "Live Link output");
    }
    if (options.osc) osc = std::make_unique<live_internal::VmcSender>(*options.osc);
    if (options.server) {
      server = std::make_unique<live_internal::WebSocketServer>(
          *options.server, options.max_line_bytes,
          LiveHelloMessage(r, options.fps, options.session.sample_rate),
          [this](std::string line) { return Accept(std::move(line)); });
    }
    // espeak-ng initialises on its first synthesis (some 20 ms): done here, not in the first
    // line's latency. It also checks the voice before any line comes.
    Said("a");
    packet_frame.subject = options.livelink_subject;
    const double rounded = std::round(options.fps);
    if (std::abs(options.fps - rounded) < 1e-9) {
      packet_frame.fps_numerator = static_cast<int32_t>(rounded);
      packet_frame.fps_denominator = 1;
    } else {
      packet_frame.fps_numerator = static_cast<int32_t>(std::lround(options.fps * 1000.0));
      packet_frame.fps_denominator = 1000;
    }
  }

  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void Note(const std::string& message) {
    if (options.notes) options.notes(message);
  }

  // Why a line is refused, or "".
  std::string Check(const std::string& line) const {
    if (line.size() > options.max_line_bytes) {
      return "a line of " + std::to_string(line.size()) + " bytes is longer than the limit (" +
             std::to_string(options.max_line_bytes) + " bytes, --max-line-bytes)";
    }
    if (line.find_first_not_of(" \t\r\n") == std::string::npos) return "the line is empty";
    return {};
  }

  std::string Accept(std::string line) {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    std::string why = Check(line);
    std::lock_guard lock(mutex);
    if (why.empty() && closed) why = "the stream is closing";
    if (!why.empty()) {
      refused.push_back(why);
      return why;
    }
    incoming.push_back({std::move(line), Elapsed()});
    wake.notify_all();
    return {};
  }

  // The first clause of a line, said; nullopt when Speak refused it (noted).
  std::optional<Event> FirstClause(Incoming line, std::vector<std::string>* rest) {
    *rest = ClausesOf(line.text);
    if (rest->empty()) return std::nullopt;
    const Clock::time_point begin = Clock::now();
    Event event;
    try {
      event.clause = Said(rest->front());
    } catch (const Error& e) {
      std::lock_guard lock(mutex);
      refused.push_back(e.what());
      Note("line refused: " + std::string(e.what()));
      rest->clear();
      return std::nullopt;
    }
    event.synthesis_seconds = std::chrono::duration<double>(Clock::now() - begin).count();
    event.starts_line = true;
    event.clauses = static_cast<int>(rest->size());
    event.line = std::move(line);
    rest->erase(rest->begin());
    return event;
  }

  std::shared_ptr<const LiveClause> Said(const std::string& clause) {
    LiveSessionOptions o = options.session;
    o.speak.synthesis.ssml = o.speak.synthesis.ssml || IsSsml(clause);
    return SpeakClause(clause, *rig, o);
  }

  // Applies an event at session time t (the frame being made).
  void Apply(Event event, double t) {
    if (event.starts_line) {
      const int number = session.StartLine(std::move(event.clause), event.clauses, t);
      LiveLineReport report;
      report.line = number;
      report.text = event.line.text;
      report.clauses = event.clauses;
      report.received = event.line.received;
      report.heard_from = t;
      report.first_clause_seconds = event.synthesis_seconds;
      summary.lines.push_back(std::move(report));
      open_reports.push_back(static_cast<int>(summary.lines.size()) - 1);
      if (server) server->SendText(LiveLineMessage(number, t, event.line.text));
    } else if (session.AwaitsClauses()) {
      session.ContinueLine(std::move(event.clause), t);
    } else {
      return;
    }
    if (!summary.lines.empty())
      summary.lines.back().duration = session.QueuedUntil() - summary.lines.back().heard_from;
  }

  // Frame k at session time t to every output.
  void Emit(int64_t k, double t) {
    session.Pose(t, &params);
    if (livelink || osc) mapping.ToValues(params, &values);
    if (livelink) {
      packet_frame.frame_number = static_cast<int32_t>(k);
      packet_frame.values = values;
      EncodeLiveLinkPacket(packet_frame, &packet);
      if (livelink->Send(packet)) {
        ++summary.livelink_packets;
        summary.livelink_bytes += static_cast<int64_t>(packet.size());
      } else {
        ++summary.send_failures;
      }
    }
    if (osc) {
      if (osc->Send(values, t)) {
        ++summary.osc_bundles;
      } else {
        ++summary.send_failures;
      }
    }
    if (server) {
      const int rate = session.sample_rate();
      const int64_t first = static_cast<int64_t>(std::llround(k * rate / options.fps));
      const int64_t end = static_cast<int64_t>(std::llround((k + 1) * rate / options.fps));
      sound.resize(static_cast<size_t>(end - first));
      session.Sound(first, sound);
      LiveFrameMessage(k, t, session.Speaking(t) ? session.current_line() : 0, params,
                       &frame_message);
      server->SendText(frame_message);
      LiveAudioMessage(k, first, rate, sound, &audio_message);
      server->SendBinary(audio_message);
      summary.audio_samples += end - first;
    }
    ++summary.frames;
    summary.seconds = t;
  }

  void Synthesize() {
    std::vector<std::string> rest;  // the current line's clauses still to synthesise
    std::unique_lock lock(mutex);
    while (!stopped) {
      // Without barge-in a line waits until the one heard has been said to its end (its last
      // clause applied, not only synthesised).
      const bool next_line =
          !incoming.empty() &&
          (options.barge_in || (rest.empty() && events.empty() && now >= queued_until));
      const bool next_clause =
          !rest.empty() && events.empty() && queued_until - now < options.look_ahead_seconds;
      if (!next_line && !next_clause) {
        wake.wait_for(lock, std::chrono::milliseconds(5));
        continue;
      }
      synthesizing = true;
      if (next_line) {
        Incoming line = std::move(incoming.front());
        incoming.pop_front();
        lock.unlock();
        std::optional<Event> event = FirstClause(std::move(line), &rest);
        lock.lock();
        if (event) events.push_back(std::move(*event));
      } else {
        const std::string clause = rest.front();
        rest.erase(rest.begin());
        lock.unlock();
        Event event;
        try {
          event.clause = Said(clause);
        } catch (const Error& e) {
          Note("clause refused: " + std::string(e.what()));
        }
        lock.lock();
        if (event.clause) events.push_back(std::move(event));
      }
      synthesizing = false;
    }
  }

  LiveSummary Run() {
    // Frames are timed from here; lines (received) and sends from t0, the streamer's making, so
    // that a line given before Run is timed from when it came.
    const Clock::time_point frames_t0 = Clock::now();
    std::thread synthesis([this] { Synthesize(); });
    const double frame_seconds = 1.0 / options.fps;
    for (int64_t k = 0; !stopped; ++k) {
      const double t = k * frame_seconds;
      const Clock::time_point due =
          frames_t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
      std::this_thread::sleep_until(due);
      if (Clock::now() - due > std::chrono::duration<double>(frame_seconds)) ++summary.late_frames;
      std::deque<Event> ready;
      bool done = false;
      {
        std::lock_guard lock(mutex);
        ready.swap(events);
        done = closed && incoming.empty() && !synthesizing && ready.empty();
      }
      for (Event& e : ready) Apply(std::move(e), t);
      done = done && !session.AwaitsClauses() && !session.Speaking(t);
      Emit(k, t);
      for (int i : open_reports) {
        LiveLineReport& r = summary.lines[i];
        r.first_frame_sent = Elapsed();
        char buffer[160];
        std::snprintf(buffer, sizeof buffer,
                      "line %d (%d clause%s): first frame sent %.0f ms after it came "
                      "(first clause synthesised in %.0f ms): ",
                      r.line, r.clauses, r.clauses == 1 ? "" : "s",
                      1000.0 * (r.first_frame_sent - r.received), 1000.0 * r.first_clause_seconds);
        Note(buffer + Excerpt(r.text));
      }
      open_reports.clear();
      {
        std::lock_guard lock(mutex);
        now = t;
        queued_until = session.QueuedUntil();
        if (!ready.empty()) wake.notify_all();
      }
      if (done) break;
    }
    stopped = true;
    wake.notify_all();
    synthesis.join();
    std::lock_guard lock(mutex);
    summary.refused = refused;
    return summary;
  }

  LiveSummary RunScripted(const std::vector<std::pair<double, std::string>>& script,
                          double seconds) {
    t0 = Clock::now();
    std::vector<std::pair<double, std::string>> lines = script;
    std::stable_sort(lines.begin(), lines.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t next = 0;
    std::vector<std::string> rest;
    const int64_t frames = static_cast<int64_t>(std::floor(seconds * options.fps + 1e-9));
    for (int64_t k = 0; k <= frames; ++k) {
      const double t = k / options.fps;
      // Without barge-in a line due waits for the one heard to end, as in Run.
      const auto may_start = [&] {
        return options.barge_in ||
               (rest.empty() && !session.AwaitsClauses() && t >= session.QueuedUntil());
      };
      while (next < lines.size() && lines[next].first <= t + 1e-9 && may_start()) {
        const std::string why = Check(lines[next].second);
        if (!why.empty()) {
          summary.refused.push_back(why);
        } else if (std::optional<Event> e = FirstClause({lines[next].second, t}, &rest)) {
          Apply(std::move(*e), t);
          summary.lines.back().received = lines[next].first;
        }
        ++next;
      }
      while (!rest.empty() && session.AwaitsClauses() &&
             session.QueuedUntil() - t < options.look_ahead_seconds) {
        Event e;
        e.clause = Said(rest.front());
        rest.erase(rest.begin());
        Apply(std::move(e), t);
      }
      Emit(k, t);
      for (int i : open_reports) summary.lines[i].first_frame_sent = t;
      open_reports.clear();
    }
    return summary;
  }
};

LiveStreamer::LiveStreamer(const Rig& rig, const LiveStreamOptions& options)
    : impl_(std::make_unique<Impl>(rig, options)) {}

LiveStreamer::~LiveStreamer() = default;

int LiveStreamer::server_port() const { return impl_->server ? impl_->server->port() : 0; }

size_t LiveStreamer::clients() const { return impl_->server ? impl_->server->clients() : 0; }

std::string LiveStreamer::Say(std::string line) { return impl_->Accept(std::move(line)); }

void LiveStreamer::Close() {
  std::lock_guard lock(impl_->mutex);
  impl_->closed = true;
  impl_->wake.notify_all();
}

void LiveStreamer::Stop() {
  impl_->stopped = true;
  impl_->wake.notify_all();
}

LiveSummary LiveStreamer::Run() { return impl_->Run(); }

LiveSummary LiveStreamer::RunScripted(const std::vector<std::pair<double, std::string>>& script,
                                      double seconds) {
  return impl_->RunScripted(script, seconds);
}

}  // namespace facies
