// facies studio [--port 8420] [--project DIR] [--host H]: the web studio (docs/cli.md): serves
// the page and its API on 127.0.0.1 (or --host, with a token) until interrupted.
#include <csignal>
#include <cstdio>
#include <thread>

#include "commands/commands.h"
#include "commands/rig_common.h"
#include "facies/core/data_dir.h"
#include "facies/core/error.h"
#include "facies/model/morphable_head.h"
#include "studio/studio_server.h"

#ifndef FACIES_THREE_JS_DIR
#define FACIES_THREE_JS_DIR "/usr/share/javascript/three"
#endif

namespace facies::cli {
namespace {

struct StudioFlags {
  int port = 8420;
  std::string project = ".";
  std::string host;
  std::string mesh, rig;
};

studio::StudioServer* g_running = nullptr;

void RunStudio(const StudioFlags& flags) {
  studio::StudioOptions options;
  options.project = flags.project;
  options.host = flags.host;
  options.port = flags.port;
  options.web = DataDir() / "studio";
  options.three = FACIES_THREE_JS_DIR;
  options.Check();
  // The Pose panel's Identity group: the morphable model's modes, for the built-in head only.
  std::unique_ptr<MorphableHead> identity;
  if (flags.mesh.empty()) {
    try {
      identity = std::make_unique<MorphableHead>(MorphableHead::Load());
    } catch (const Error& e) {
      std::fprintf(stderr, "facies studio: no identity modes (%s)\n", e.what());
    }
  }
  studio::StudioServer server(options, LoadRig(flags.mesh, flags.rig), std::move(identity));
  const std::string url = server.Bind();
  std::printf("facies studio: %s (project %s; Ctrl-C stops it)\n", url.c_str(),
              std::filesystem::absolute(flags.project).lexically_normal().c_str());
  if (!flags.host.empty()) {
    std::printf("facies studio: listening on %s: every request needs the token above\n",
                flags.host.c_str());
  }
  std::fflush(stdout);
  // SIGINT / SIGTERM stop the server; the process then exits 0 through main().
  g_running = &server;
  const auto stop = [](int) {
    if (g_running) g_running->Stop();
  };
  std::signal(SIGINT, stop);
  std::signal(SIGTERM, stop);
  server.Run();
  g_running = nullptr;
}

}  // namespace

void AddStudioCommand(CLI::App& app) {
  auto flags = std::make_shared<StudioFlags>();
  CLI::App* command = app.add_subcommand(
      "studio", "Serve the web studio (pose, say, timeline, export) on 127.0.0.1");
  command->add_option("--port", flags->port, "Port (0: any free port, printed)")
      ->check(CLI::Range(0, 65535));
  command->add_option("--project", flags->project,
                      "Project folder: every file the studio reads or writes is in it (created "
                      "when missing; default: the current folder)");
  command->add_option("--host", flags->host,
                      "Listen on this address instead of 127.0.0.1 (e.g. 0.0.0.0); a random "
                      "token is then required on every request (printed in the address)");
  command->add_option("mesh", flags->mesh,
                      "Mesh with the 68 named landmarks (default: the built-in head)");
  command->add_option("--rig", flags->rig, "Rig file (default: the built-in head's rig)");
  command->callback([flags] { RunStudio(*flags); });
}

}  // namespace facies::cli
