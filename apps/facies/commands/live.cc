// facies live [--livelink HOST:PORT] [--osc HOST:PORT] [--ws [HOST:]PORT]: lines from stdin (and
// POST /say, and the WebSocket) said by the head and streamed at 60 Hz as Live Link Face
// packets, VMC over OSC and a WebSocket of rig parameters and sound. facies live --from-livelink
// PORT: Live Link Face packets (an iPhone) drive the head; -o writes the take.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "commands/animation_output.h"
#include "commands/commands.h"
#include "commands/common.h"
#include "commands/rig_common.h"
#include "facies/core/error.h"
#include "facies/live/live_stream.h"
#include "facies/live/livelink_take.h"

namespace facies::cli {
namespace {

struct LiveCliOptions {
  std::string livelink, osc, ws;
  std::string subject = "facies";
  int from_livelink = -1;
  std::string listen = "0.0.0.0";
  std::string output, format;
  int64_t frames = 0;
  double seconds = 0.0, idle = 0.0;
  std::string voice = "en-us";
  int rate = 175, pitch = 50;
  std::vector<std::string> emotions;
  bool still = false;
  bool queue = false;
  bool no_stdin = false;
  double fps = 60.0, look_ahead = 1.0, blend = 0.1;
  int max_line_bytes = 2000;
  std::string mesh, rig;
  std::string backend = "auto";
};

// Ctrl-C: the handler only raises the flag; a watcher thread stops the stream.
std::atomic<bool> g_live_interrupted{false};
void OnLiveInterrupt(int) { g_live_interrupted = true; }

void PrintLiveNote(const std::string& note) {
  std::fprintf(stderr, "facies live: %s\n", note.c_str());
  std::fflush(stderr);
}

void RunFromLiveLink(const LiveCliOptions& o) {
  if (!o.livelink.empty() || !o.osc.empty() || !o.ws.empty()) {
    throw Error("--from-livelink takes packets in; it writes the take with -o (the outputs " +
                std::string("--livelink, --osc and --ws are for lines said)"));
  }
  AnimationWriteOptions write;
  write.format = o.format;
  const Rig rig = LoadRig(o.mesh, o.rig);
#if FACIES_WITH_RENDER
  std::unique_ptr<Renderer> renderer;
  const bool video = !o.output.empty() &&
                     AnimationFormatFor(o.output, write, CliAnimationFormats()).name() == "mp4";
  if (video) renderer = std::make_unique<Renderer>(RenderBackendFromString(o.backend));
  const AnimationFormats formats = CliAnimationFormats({}, renderer.get());
#else
  const bool video = false;
  const AnimationFormats formats = CliAnimationFormats();
#endif
  if (!o.output.empty()) {
    AnimationFormatFor(o.output, write, formats);  // an unknown format fails before listening
    CheckNotAnInput(o.output, {o.mesh, o.rig});
    CheckOutputFolder(o.output);
  }
  LiveLinkReceiver receiver(o.listen, o.from_livelink);
  std::fprintf(stderr,
               "facies live: listening for Live Link Face packets on %s:%d (UDP)%s; Ctrl-C "
               "ends the take\n",
               o.listen.c_str(), receiver.port(),
               o.output.empty() ? "" : (", the take goes to " + o.output).c_str());
  LiveLinkTake take(rig);
  LiveLinkInputOptions input;
  input.frames = o.frames;
  input.seconds = o.seconds;
  input.idle_seconds = o.idle;
  std::signal(SIGINT, OnLiveInterrupt);
  std::signal(SIGTERM, OnLiveInterrupt);
  const LiveLinkInputSummary summary =
      ReceiveLiveLink(receiver, take, input, &g_live_interrupted, PrintLiveNote);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::printf(
      "received %lld frames (%.2f s of take), %lld malformed packets skipped; %s bytes: "
      "%.1f kbit/s\n",
      static_cast<long long>(summary.frames), summary.seconds,
      static_cast<long long>(summary.malformed), WithThousands(summary.bytes).c_str(),
      summary.bits_per_second() / 1000.0);
  if (o.output.empty()) return;
  if (take.frames() == 0) throw Error("no Live Link frame came: nothing written to " + o.output);
  WriteAnimationFile(take.ToAnimation(), rig, o.output, write, formats, {o.mesh, o.rig}, video);
}

void RunLive(const LiveCliOptions& o) {
  if (o.from_livelink >= 0) return RunFromLiveLink(o);
  if (o.livelink.empty() && o.osc.empty() && o.ws.empty()) {
    throw Error("nothing to stream to: give --livelink HOST:PORT (Unreal's Live Link), --osc " +
                std::string("HOST:PORT (VMC) and/or --ws [HOST:]PORT (WebSocket and POST /say)"));
  }
  LiveStreamOptions options;
  SpeakOptions& speak = options.session.speak;
  speak.synthesis.voice = o.voice;
  speak.synthesis.rate = o.rate;
  speak.synthesis.pitch = o.pitch;
  speak.emotions = ParseAssignments(o.emotions, "--emotion");
  speak.fps = o.fps;
  if (o.still) options.session.life = LifeOptions::Still();
  options.session.blend_seconds = o.blend;
  options.fps = o.fps;
  options.look_ahead_seconds = o.look_ahead;
  options.barge_in = !o.queue;
  options.max_line_bytes = static_cast<size_t>(o.max_line_bytes);
  options.livelink_subject = o.subject;
  if (!o.livelink.empty()) options.livelink = ParseEndpoint(o.livelink, "--livelink");
  if (!o.osc.empty()) options.osc = ParseEndpoint(o.osc, "--osc");
  if (!o.ws.empty()) options.server = ParseEndpoint(o.ws, "--ws", 0);
  options.notes = PrintLiveNote;
  // Shared with the thread that reads stdin, which may outlive Run (a read cannot be
  // interrupted): the rig and the streamer live as long as either needs them.
  const auto rig = std::make_shared<const Rig>(LoadRig(o.mesh, o.rig));
  auto streamer_owner = std::make_shared<LiveStreamer>(*rig, options);
  LiveStreamer& streamer = *streamer_owner;

  std::string to;
  if (options.livelink) {
    to += " Live Link to " + options.livelink->host + ":" + std::to_string(options.livelink->port) +
          " (UDP, subject '" + o.subject + "');";
  }
  if (options.osc) {
    to += " VMC to " + options.osc->host + ":" + std::to_string(options.osc->port) + " (OSC);";
  }
  if (options.server) {
    to += " WebSocket ws://" + options.server->host + ":" + std::to_string(streamer.server_port()) +
          "/ and POST http://" + options.server->host + ":" +
          std::to_string(streamer.server_port()) + "/say;";
  }
  to.pop_back();
  std::fprintf(stderr, "facies live: %g Hz to%s\n", o.fps, to.c_str());
  std::fprintf(stderr, "facies live: %s\n",
               o.no_stdin ? "lines from the server only; Ctrl-C ends"
                          : "one line to say per line of stdin; end of input ends once it is said");
  std::fflush(stderr);

  std::signal(SIGINT, OnLiveInterrupt);
  std::signal(SIGTERM, OnLiveInterrupt);
  std::atomic<bool> finished{false};
  std::thread watcher([&] {
    while (!finished) {
      if (g_live_interrupted) {
        streamer.Stop();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  if (!o.no_stdin) {
    // Detached: a read of stdin cannot be interrupted, and the process ends with the stream.
    std::thread([kept = std::make_pair(rig, streamer_owner)] {
      LiveStreamer& lines_to = *kept.second;
      std::string line;
      while (std::getline(std::cin, line)) {
        const std::string refused = lines_to.Say(line);
        if (!refused.empty()) PrintLiveNote("line refused: " + refused);
      }
      lines_to.Close();
    }).detach();
  }
  const LiveSummary summary = streamer.Run();
  finished = true;
  watcher.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::printf("sent %lld frames (%.2f s at %g Hz), %zu line%s",
              static_cast<long long>(summary.frames), summary.seconds, o.fps, summary.lines.size(),
              summary.lines.size() == 1 ? "" : "s");
  if (options.livelink) {
    std::printf("; %lld Live Link packets, %s bytes (%.1f kbit/s)",
                static_cast<long long>(summary.livelink_packets),
                WithThousands(summary.livelink_bytes).c_str(),
                summary.seconds > 0 ? 8e-3 * summary.livelink_bytes / summary.seconds : 0.0);
  }
  if (options.osc) std::printf("; %lld VMC bundles", static_cast<long long>(summary.osc_bundles));
  if (options.server) {
    std::printf("; %s audio samples over the WebSocket",
                WithThousands(summary.audio_samples).c_str());
  }
  std::printf("\n");
  if (summary.late_frames > 0 || summary.send_failures > 0) {
    std::printf(
        "%lld frames late by more than a frame; %lld datagrams not delivered (a UDP "
        "port with nothing listening refuses them)\n",
        static_cast<long long>(summary.late_frames), static_cast<long long>(summary.send_failures));
  }
}

}  // namespace

void AddLiveCommand(CLI::App& app) {
  auto o = std::make_shared<LiveCliOptions>();
  CLI::App* command = app.add_subcommand(
      "live",
      "Say lines from stdin (or POST /say, or a WebSocket) and stream the face in real time: "
      "Live Link Face (Unreal), VMC over OSC, a WebSocket of rig parameters and sound; or, "
      "with --from-livelink, drive the head from Live Link Face packets");
  command->add_option("--livelink", o->livelink,
                      "Send Live Link Face UDP packets to HOST:PORT (Unreal's Live Link plugin "
                      "listens on 11111)");
  command->add_option("--subject", o->subject, "The Live Link subject name Unreal lists")
      ->capture_default_str();
  command->add_option("--osc", o->osc,
                      "Send VMC protocol OSC to HOST:PORT (VSeeFace and most VMC receivers "
                      "listen on 39539)");
  command->add_option("--ws", o->ws,
                      "Serve a WebSocket of rig parameters and sound, and POST /say, on "
                      "[HOST:]PORT (HOST 127.0.0.1 unless given; PORT 0 picks a free one)");
  command->add_flag("--no-stdin", o->no_stdin,
                    "Do not read lines from stdin: lines come from the server only, until Ctrl-C");
  command->add_flag("--queue", o->queue,
                    "A new line waits for the one heard to end (default: it interrupts it)");
  command
      ->add_option("--blend", o->blend,
                   "Seconds over which an interrupted line blends into the new one")
      ->check(FiniteNumber(0.0, 2.0))
      ->capture_default_str();
  command
      ->add_option("--look-ahead", o->look_ahead,
                   "Seconds ahead of the clause heard that the next one is synthesised")
      ->check(FiniteNumber(0.0, 60.0))
      ->capture_default_str();
  command->add_option("--max-line-bytes", o->max_line_bytes, "Longer lines are refused")
      ->check(WholeNumber(1, 20000))
      ->capture_default_str();
  command->add_option("--fps", o->fps, "Frames sent a second")
      ->check(FiniteNumber(1.0, 240.0))
      ->capture_default_str();
  AddVoiceOptions(command, &o->voice, &o->rate, &o->pitch);
  command->add_option("--emotion", o->emotions, "Say the lines with an expression: happiness=0.5")
      ->delimiter(',');
  command->add_flag("--still", o->still, "No blinks, gaze shifts or head sway");
  command
      ->add_option("--from-livelink", o->from_livelink,
                   "Receive Live Link Face packets on this UDP PORT (an iPhone's Live Link Face "
                   "app; 0 picks a free one) and drive the head with them")
      ->check(WholeNumber(0, 65535));
  command
      ->add_option("--listen", o->listen,
                   "--from-livelink: the address to listen on (0.0.0.0: every interface)")
      ->capture_default_str();
  command->add_option("-o,--output", o->output,
                      "--from-livelink: write the take (json timeline, glb, csv, mp4, ...)");
  command->add_option("--format", o->format,
                      "--from-livelink: the output's format (default: by "
                      "its extension)");
  command->add_option("--frames", o->frames, "--from-livelink: stop after this many frames")
      ->check(WholeNumber(0, int64_t{1} << 40));
  command->add_option("--seconds", o->seconds, "--from-livelink: stop after this much take time")
      ->check(FiniteNumber(0.0, 86400.0));
  command
      ->add_option("--idle", o->idle,
                   "--from-livelink: stop when no packet came for this many seconds")
      ->check(FiniteNumber(0.0, 86400.0));
  command->add_option("--mesh", o->mesh, "The head (default: the built-in head)");
  command->add_option("--rig", o->rig, "Rig file (default: the built-in head's rig)");
  AddBackendOption(command, &o->backend);
  command->callback([o] { RunLive(*o); });
}

}  // namespace facies::cli
