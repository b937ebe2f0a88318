#include "studio/studio_server.h"

#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "facies/core/file.h"
#include "studio/http_error.h"
#include "studio/project_dir.h"
#include "studio/request_guard.h"
#if FACIES_WITH_CAPTURE
#include "studio/studio_capture.h"
#endif
#include "studio/studio_face.h"
#include "studio/studio_head.h"
#include "studio/studio_speech.h"
#include "studio/studio_timeline.h"

namespace facies::studio {

namespace {

constexpr const char* kJson = "application/json";
constexpr const char* kBinary = "application/octet-stream";

void SendError(httplib::Response& res, int status, const std::string& message) {
  res.status = status;
  res.set_content(nlohmann::json{{"error", message}, {"status", status}}.dump(), kJson);
}

// A handler whose errors become JSON replies: HttpError with its status, bad input
// (facies::Error, malformed JSON) 400, anything else 500.
httplib::Server::Handler Guarded(
    std::function<void(const httplib::Request&, httplib::Response&)> body) {
  return [body = std::move(body)](const httplib::Request& req, httplib::Response& res) {
    try {
      body(req, res);
    } catch (const HttpError& e) {
      SendError(res, e.status(), e.what());
    } catch (const Error& e) {
      SendError(res, 400, e.what());
    } catch (const nlohmann::json::exception& e) {
      SendError(res, 400, std::string("malformed JSON: ") + e.what());
    } catch (const std::exception& e) {
      SendError(res, 500, std::string("internal error: ") + e.what());
    }
    // A small reply closes its connection: httplib writes the headers and the body apart, and
    // on a kept-alive connection the body then waited for the client's delayed ACK (some 40 ms
    // a reply, measured); a new loopback connection costs far less.
    if (res.body.size() < 16384) res.set_header("Connection", "close");
  };
}

nlohmann::json JsonBody(const httplib::Request& req) {
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind(kJson, 0) != 0) {
    throw HttpError(415,
                    "expected Content-Type: application/json, got '" + type.substr(0, 60) + "'");
  }
  return nlohmann::json::parse(req.body);
}

bool Flag(const httplib::Request& req, const char* name) {
  return req.has_param(name) && req.get_param_value(name) == "1";
}

const char* MimeOf(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".json") return kJson;
  if (ext == ".wav") return "audio/wav";
  if (ext == ".mp4") return "video/mp4";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".tsv" || ext == ".csv" || ext == ".txt") return "text/plain";
  return kBinary;  // never text/html: a project file is not run as a page of this origin
}

}  // namespace

void StudioOptions::Check() const {
  if (project.empty()) throw Error("--project: expected a folder");
  if (port < 0 || port > 65535) throw Error("--port: expected 0..65535");
  if (!std::filesystem::is_regular_file(web / "index.html")) {
    throw Error(web.string() + ": the studio's page (index.html) is missing");
  }
  if (!std::filesystem::is_regular_file(three / "three.min.js")) {
    throw Error(three.string() + ": three.js is missing (install Debian's libjs-three)");
  }
}

struct StudioServer::State {
  State(const StudioOptions& o, Rig rig, std::unique_ptr<MorphableHead> identity)
      : options(o), project(o.project), head(rig, std::move(identity)) {
    head_now = {{"conformation", nlohmann::json::object()}, {"identity", nlohmann::json::array()}};
    face = std::make_shared<const StudioFace>(std::move(rig));
  }
  // The face posed now. A request takes its own reference for as long as it runs, so a head
  // change (which swaps in a new face) never pulls the rig out from under it.
  std::shared_ptr<const StudioFace> Face() const {
    std::lock_guard lock(face_mutex);
    return face;
  }
  StudioOptions options;
  ProjectDir project;
  StudioHead head;
  mutable std::mutex face_mutex;  // guards face and head_now
  std::shared_ptr<const StudioFace> face;
  nlohmann::json head_now;  // the head's values, as /api/head last set them
  int head_generation = 0;
  std::mutex head_build_mutex;  // one new head built at a time
  StudioSpeech speech;
  ExportProgress progress;
  std::mutex export_mutex;  // one export at a time (a video renders on all cores)
  httplib::Server server;
  std::unique_ptr<RequestGuard> guard;
  int port = 0;
};

StudioServer::StudioServer(const StudioOptions& options, Rig rig,
                           std::unique_ptr<MorphableHead> identity)
    : state_(std::make_unique<State>(options, std::move(rig), std::move(identity))) {
  options.Check();
}

StudioServer::~StudioServer() = default;

std::string StudioServer::Bind() {
  State& s = *state_;
  const bool remote = !s.options.host.empty();
  const std::string address = remote ? s.options.host : "127.0.0.1";
  if (s.options.port == 0) {
    s.port = s.server.bind_to_any_port(address);
    if (s.port <= 0) throw Error("--host " + address + ": cannot bind a port");
  } else {
    if (!s.server.bind_to_port(address, s.options.port)) {
      throw Error("--port " + std::to_string(s.options.port) + ": cannot listen on " + address +
                  " (in use?)");
    }
    s.port = s.options.port;
  }
  std::vector<std::string> hosts = {"127.0.0.1", "localhost"};
  const bool wildcard = address == "0.0.0.0" || address == "::";
  if (remote && !wildcard)
    hosts.push_back(address.find(':') != std::string::npos ? "[" + address + "]" : address);
  s.guard = std::make_unique<RequestGuard>(hosts, s.port, remote && wildcard,
                                           remote ? RandomToken() : std::string());

  httplib::Server& server = s.server;
  server.set_payload_max_length(s.options.max_upload_bytes);
  server.set_default_headers({
      {"X-Content-Type-Options", "nosniff"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "no-referrer"},
      {"Cache-Control", "no-store"},
      {"Content-Security-Policy",
       "default-src 'self'; img-src 'self' data: blob:; media-src 'self' blob: data:; "
       "style-src 'self'; frame-ancestors 'none'; "
       // The Live panel's WebSocket to `facies live --ws` on this machine (another port).
       "connect-src 'self' ws://127.0.0.1:* ws://localhost:*"},
  });
  server.set_pre_routing_handler([&s](const httplib::Request& req, httplib::Response& res) {
    const std::string refusal = s.guard->Refusal(
        req.method, req.get_header_value("Host"), req.get_header_value("Origin"),
        req.get_header_value("Sec-Fetch-Site"), req.get_header_value("X-Facies-Token"),
        req.get_param_value("token"), req.get_header_value("Cookie"));
    if (!refusal.empty()) {
      SendError(res, 403, refusal);
      return httplib::Server::HandlerResponse::Handled;
    }
    // The page's address carries the token once; the cookie carries it for the page's own
    // requests (scripts, API calls), never to another site (SameSite=Strict).
    if (!s.guard->token().empty() && req.get_param_value("token") == s.guard->token()) {
      res.set_header("Set-Cookie",
                     "facies_token=" + s.guard->token() + "; Path=/; HttpOnly; SameSite=Strict");
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const char* what = res.status == 413   ? "the request is larger than the studio accepts"
                       : res.status == 404 ? "no such page or API call"
                       : res.status == 400 ? "malformed request"
                                           : "refused";
    SendError(res, res.status, what);
  });
  server.set_mount_point("/three", s.options.three.string());
  server.set_mount_point("/", s.options.web.string());
  server.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");

  server.Get("/api/info", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               nlohmann::json info = s.Face()->Info();
               info["head"] = s.head.Info();
               {
                 std::lock_guard lock(s.face_mutex);
                 info["head"]["now"] = s.head_now;
                 info["head"]["generation"] = s.head_generation;
               }
               info["project"] = s.project.root().string();
               info["max_upload_bytes"] = s.options.max_upload_bytes;
               info["capture"] = FACIES_WITH_CAPTURE != 0;
               res.set_content(info.dump(), kJson);
             }));
  server.Get("/api/mesh/indices", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(s.Face()->Indices(), kBinary);
             }));
  server.Get("/api/mesh/colors", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(s.Face()->Colors(), kBinary);
             }));
  server.Get("/api/mesh/positions", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(s.Face()->RestPositions(), kBinary);
             }));
  server.Get("/api/muscles", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(s.Face()->Muscles().dump(), kJson);
             }));
  server.Get("/api/morphs", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               const auto face = s.Face();
               res.set_content(face->MorphTargets(), kBinary);
             }));
  // A pose: JSON (an expression) or the Float32 values of every parameter; the reply is the
  // posed positions (Float32), the deform time in X-Facies-Deform-Ms.
  server.Post("/api/deform", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                const auto face = s.Face();
                const RigParams params = req.get_header_value("Content-Type") == kBinary
                                             ? face->FromBinary(req.body)
                                             : face->Expression(JsonBody(req));
                double ms = 0.0;
                res.set_content(face->Deform(params, &ms), kBinary);
                char buffer[32];
                std::snprintf(buffer, sizeof(buffer), "%.3f", ms);
                res.set_header("X-Facies-Deform-Ms", buffer);
              }));
  // An expression's parameter values (the morph-target path poses with them on the page).
  server.Post("/api/expression", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                res.set_content(
                    nlohmann::json{{"values", s.Face()->Expression(JsonBody(req)).values}}.dump(),
                    kJson);
              }));
  // A new rest head (the Pose panel's Conformation and Identity groups): a rig built on it
  // and swapped in; posing goes on with the face before until then. The reply: the head's
  // values (the identity's weights drawn, for a seed), the build time, the generation.
  server.Post("/api/head", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                const HeadRequest request = s.head.Parse(JsonBody(req));
                std::lock_guard build(s.head_build_mutex);
                const auto start = std::chrono::steady_clock::now();
                Rig rig = s.head.Build(request);
                const auto built = std::chrono::steady_clock::now();
                auto face = std::make_shared<const StudioFace>(std::move(rig));
                const auto ms = [](auto a, auto b) {
                  return std::chrono::duration<double, std::milli>(b - a).count();
                };
                nlohmann::json conformation = nlohmann::json::object();
                for (const auto& [name, value] : request.conformation) conformation[name] = value;
                std::vector<float> identity(request.identity.data(),
                                            request.identity.data() + request.identity.size());
                while (!identity.empty() && identity.back() == 0.0f) identity.pop_back();
                nlohmann::json reply = {{"conformation", conformation}, {"identity", identity}};
                {
                  std::lock_guard lock(s.face_mutex);
                  std::swap(s.face, face);  // the face before is let go out of the lock
                  s.head_now = reply;
                  reply["generation"] = ++s.head_generation;
                }
                reply["build_ms"] = ms(start, built);
                reply["total_ms"] = ms(start, std::chrono::steady_clock::now());
                res.set_content(reply.dump(), kJson);
              }));
  server.Post("/api/say", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                res.set_content(s.speech.Say(JsonBody(req), s.Face()->rig()).dump(), kJson);
              }));
  server.Post("/api/sample", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                res.set_content(SampleTimeline(JsonBody(req), s.Face()->rig()).dump(), kJson);
              }));
  server.Get("/api/files", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(nlohmann::json{{"files", s.project.List()}}.dump(), kJson);
             }));
  server.Get("/api/file", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
               const std::filesystem::path file = s.project.Existing(req.get_param_value("path"));
               res.set_content(ReadFileToString(file), MimeOf(file));
             }));
  // An upload into the project (a photo, a recording): never over a file unless overwrite=1.
  server.Put(
      "/api/file", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
        const std::filesystem::path file =
            s.project.Create(req.get_param_value("path"), Flag(req, "overwrite"));
        WriteFileAtomically(file, req.body);
        res.status = 201;
        res.set_content(
            nlohmann::json{{"path", s.project.Relative(file)}, {"bytes", req.body.size()}}.dump(),
            kJson);
      }));
  server.Get("/api/scene", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
               res.set_content(
                   OpenTimeline(s.project, req.get_param_value("path"), s.Face()->rig()).dump(),
                   kJson);
             }));
  server.Post("/api/scene", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                res.set_content(SaveTimeline(s.project, JsonBody(req)).dump(), kJson);
              }));
  server.Post("/api/export", Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                std::unique_lock lock(s.export_mutex, std::try_to_lock);
                if (!lock.owns_lock())
                  throw HttpError(409, "an export is running; wait for it to finish");
                res.set_content(ExportTimeline(s.project, JsonBody(req), s.Face()->rig(),
                                               s.speech.Last(), &s.progress)
                                    .dump(),
                                kJson);
              }));
#if FACIES_WITH_CAPTURE
  server.Post("/api/capture/solve",
              Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                res.set_content(SolveCaptureProject(s.project, JsonBody(req)).dump(), kJson);
              }));
  server.Post("/api/capture/reconstruct",
              Guarded([&s](const httplib::Request& req, httplib::Response& res) {
                std::unique_lock lock(s.export_mutex, std::try_to_lock);
                if (!lock.owns_lock()) throw HttpError(409, "an export is running; wait for it");
                res.set_content(ReconstructCaptureProject(s.project, JsonBody(req)).dump(), kJson);
              }));
#endif
  server.Get("/api/export/progress", Guarded([&s](const httplib::Request&, httplib::Response& res) {
               res.set_content(nlohmann::json{{"done", s.progress.done.load()},
                                              {"total", s.progress.total.load()}}
                                   .dump(),
                               kJson);
             }));

  const std::string shown =
      remote && address.find(':') != std::string::npos ? "[" + address + "]" : address;
  std::string url = "http://" + shown + ":" + std::to_string(s.port) + "/";
  if (!s.guard->token().empty()) url += "?token=" + s.guard->token();
  return url;
}

void StudioServer::Run() { state_->server.listen_after_bind(); }

void StudioServer::Stop() { state_->server.stop(); }

}  // namespace facies::studio
