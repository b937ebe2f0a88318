// facies live's engine: lines in (Say, the HTTP endpoint, the WebSocket), said through a
// LiveSession with bounded look-ahead (a clause synthesised while the one before it is heard),
// and the face sent at a fixed frame rate as Live Link Face UDP packets, a WebSocket of rig
// parameters and sound, and OSC in the VMC protocol. Run() keeps real time on its own threads;
// RunScripted() steps a scripted session as fast as it can, for tests and measurements.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "facies/live/endpoint.h"
#include "facies/live/live_session.h"
#include "facies/rig/rig.h"

namespace facies {

struct LiveStreamOptions {
  LiveSessionOptions session;
  double fps = 60.0;  // frames sent a second (Live Link, WebSocket, OSC)
  // How far ahead of the clause heard the next one is synthesised (s): the look-ahead's bound.
  double look_ahead_seconds = 1.0;
  // A new line interrupts the one heard (true), or waits for it to end (false).
  bool barge_in = true;
  size_t max_line_bytes = 2000;             // longer lines are refused, naming their length
  std::optional<Endpoint> livelink;         // Live Link Face packets to this UDP endpoint
  std::string livelink_subject = "facies";  // the subject Unreal lists
  std::optional<Endpoint> osc;              // VMC over OSC to this UDP endpoint
  std::optional<Endpoint> server;           // the WebSocket and POST /say (port 0: ephemeral)
  // Messages for the user (a line heard, a line refused); called from the stream's threads.
  std::function<void(const std::string&)> notes;
  // Throws facies::Error naming the field.
  void Check() const;
};

// One line as it went: when it came and when its first frame was sent (steady-clock seconds
// since the stream began; in a scripted run, session seconds and the wall time it took).
struct LiveLineReport {
  int line = 0;
  std::string text;
  int clauses = 0;
  double received = 0.0;
  double first_frame_sent = 0.0;      // the first frame sent that moves with the line
  double heard_from = 0.0;            // the session time the line's sound starts
  double duration = 0.0;              // its clauses' sound (s)
  double first_clause_seconds = 0.0;  // how long its first clause took to synthesise (wall)
};

struct LiveSummary {
  int64_t frames = 0;         // frames sent
  int64_t audio_samples = 0;  // samples sent over the WebSocket
  int64_t livelink_packets = 0, livelink_bytes = 0;
  int64_t osc_bundles = 0;
  int64_t send_failures = 0;  // datagrams the system refused (no listener, full buffer)
  int64_t late_frames = 0;    // real time: frames sent more than a frame late
  std::vector<LiveLineReport> lines;
  std::vector<std::string> refused;  // lines refused, with the reason
  double seconds = 0.0;              // session time covered
};

class LiveStreamer {
 public:
  // Opens the outputs and the server (the ports are had here). Keeps a pointer to the rig.
  // Throws facies::Error naming the option and address when a port is in use or an option bad.
  LiveStreamer(const Rig& rig, const LiveStreamOptions& options);
  ~LiveStreamer();
  LiveStreamer(const LiveStreamer&) = delete;
  LiveStreamer& operator=(const LiveStreamer&) = delete;

  // The server's port (the ephemeral one when 0 was asked), or 0 without a server.
  int server_port() const;
  // WebSocket clients connected now.
  size_t clients() const;
  // A line to say (thread-safe). Returns "" or the reason it is refused (too long, empty,
  // after Close).
  std::string Say(std::string line);
  // No more lines will come (stdin closed): Run returns once what was said has been heard.
  void Close();
  // Run returns at its next frame.
  void Stop();

  // Sends frames in real time until Stop, or Close and the last line heard.
  LiveSummary Run();
  // A scripted session: each (session time, line) said at that time, frames stepped from 0 to
  // `seconds` with no clock (as fast as the work allows), synthesis on the calling thread, so
  // that the messages sent are the same every run. Lines given to Say are ignored.
  LiveSummary RunScripted(const std::vector<std::pair<double, std::string>>& script,
                          double seconds);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facies
