// facies studio's HTTP server (cpp-httplib): the page and three.js as static files, and the
// JSON / binary API that the page calls (docs/architecture.md, "The studio"). Every request
// passes the RequestGuard first; every file a request names goes through ProjectDir.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "facies/model/morphable_head.h"
#include "facies/rig/rig.h"

namespace facies::studio {

struct StudioOptions {
  std::filesystem::path project;  // where scenes, exports and uploads live (created if missing)
  std::string host;             // empty: 127.0.0.1 only; else this address, and a token is required
  int port = 8420;              // 0: any free port
  std::filesystem::path web;    // the page: data/studio
  std::filesystem::path three;  // three.js (Debian's libjs-three)
  size_t max_upload_bytes = size_t{16} << 20;
  // Throws facies::Error naming the field.
  void Check() const;
};

class StudioServer {
 public:
  // `identity`: the morphable head whose modes the Pose panel's Identity group sets, where the
  // rig's head is the built-in one; null turns the group off.
  StudioServer(const StudioOptions& options, Rig rig,
               std::unique_ptr<MorphableHead> identity = nullptr);
  ~StudioServer();
  // Binds the port (throws facies::Error when it cannot) and returns the address to open,
  // with the token when there is one.
  std::string Bind();
  // Serves until Stop() (from another thread or a signal handler's thread).
  void Run();
  void Stop();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace facies::studio
