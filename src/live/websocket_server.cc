#include "websocket_server.h"

#include <atomic>
#include <utility>  // before Boost: 1.74's asio/awaitable.hpp uses std::exchange unincluded
// clang-format off
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
// clang-format on
#include <deque>
#include <future>
#include <mutex>
#include <set>
#include <thread>

#include "facies/core/error.h"

namespace facies::live_internal {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

// A slow client past this many queued messages (about a minute of frames and sound) is dropped
// rather than let the server's memory grow without bound.
constexpr size_t kMaxClientBacklog = 16384;

// A page of another site must not make the server speak: a browser sends Origin with every
// cross-site request, and only pages from this machine are let through. "null" is refused: a
// sandboxed frame or a data: page of any site sends it.
bool LocalOrigin(beast::string_view origin) {
  if (origin.empty()) return true;
  for (const char* prefix : {"http://127.0.0.1", "http://localhost", "https://127.0.0.1",
                             "https://localhost", "file://"}) {
    const size_t n = std::char_traits<char>::length(prefix);
    if (origin.size() >= n && origin.substr(0, n) == prefix &&
        (origin.size() == n || origin[n] == ':' || origin[n] == '/'))
      return true;
  }
  return false;
}

}  // namespace

struct WebSocketServer::Impl {
  struct Message {
    std::string text;
    std::vector<uint8_t> binary;
    bool is_binary = false;
  };
  struct Client;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  size_t max_line_bytes = 0;
  std::string hello;
  LineHandler on_line;
  std::set<std::shared_ptr<Client>> clients;  // touched on the I/O thread only
  std::atomic<size_t> client_count{0};
  std::atomic<size_t> max_backlog{0};
  std::thread thread;
  int port = 0;

  struct Client : std::enable_shared_from_this<Client> {
    Impl* server;
    websocket::stream<beast::tcp_stream> ws;
    beast::flat_buffer buffer;
    std::deque<std::shared_ptr<const Message>> queue;
    bool open = false;

    Client(Impl* s, tcp::socket socket) : server(s), ws(std::move(socket)) {}

    void Accept(http::request<http::string_body> request) {
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws.read_message_max(server->max_line_bytes);
      ws.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return;
        self->open = true;
        self->server->clients.insert(self);
        self->server->client_count = self->server->clients.size();
        auto hello = std::make_shared<Message>();
        hello->text = self->server->hello;
        self->Queue(hello);
        self->Read();
      });
    }
    void Read() {
      ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, size_t) {
        if (ec) return self->Close();
        std::string line = beast::buffers_to_string(self->buffer.data());
        self->buffer.consume(self->buffer.size());
        const std::string refused = self->server->on_line(std::move(line));
        if (!refused.empty()) {
          auto reply = std::make_shared<Message>();
          reply->text =
              std::string("{\"type\":\"error\",\"message\":") + "\"" + EscapedJson(refused) + "\"}";
          self->Queue(reply);
        }
        self->Read();
      });
    }
    static std::string EscapedJson(const std::string& s) {
      std::string out;
      for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        out += c;
      }
      return out;
    }
    void Queue(std::shared_ptr<const Message> message) {
      if (!open) return;
      if (queue.size() >= kMaxClientBacklog) return Close();
      queue.push_back(std::move(message));
      if (queue.size() > server->max_backlog) server->max_backlog = queue.size();
      if (queue.size() == 1) Write();
    }
    void Write() {
      const Message& m = *queue.front();
      ws.binary(m.is_binary);
      auto done = [self = shared_from_this()](beast::error_code ec, size_t) {
        if (ec) return self->Close();
        self->queue.pop_front();
        if (!self->queue.empty()) self->Write();
      };
      if (m.is_binary) {
        ws.async_write(asio::buffer(m.binary), std::move(done));
      } else {
        ws.async_write(asio::buffer(m.text), std::move(done));
      }
    }
    void Close() {
      if (!open) return;
      open = false;
      queue.clear();
      server->clients.erase(shared_from_this());
      server->client_count = server->clients.size();
      beast::error_code ignored;
      beast::get_lowest_layer(ws).socket().close(ignored);
    }
  };

  // One HTTP request: a WebSocket upgrade, or POST /say.
  struct Request : std::enable_shared_from_this<Request> {
    Impl* server;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    http::request_parser<http::string_body> parser;
    http::response<http::string_body> response;

    Request(Impl* s, tcp::socket socket) : server(s), stream(std::move(socket)) {
      parser.body_limit(server->max_line_bytes);
    }
    void Start() {
      stream.expires_after(std::chrono::seconds(30));
      http::async_read(
          stream, buffer, parser,
          [self = shared_from_this()](beast::error_code ec, size_t) { self->Handle(ec); });
    }
    void Handle(beast::error_code ec) {
      if (ec == http::error::body_limit) {
        return Reply(
            http::status::payload_too_large,
            "the line is longer than " + std::to_string(server->max_line_bytes) + " bytes");
      }
      if (ec) return;
      http::request<http::string_body> request = parser.release();
      if (!LocalOrigin(request[http::field::origin])) {
        return Reply(http::status::forbidden, "requests from other sites are refused (Origin '" +
                                                  std::string(request[http::field::origin]) + "')");
      }
      if (websocket::is_upgrade(request)) {
        stream.expires_never();
        auto client = std::make_shared<Client>(server, stream.release_socket());
        client->Accept(std::move(request));
        return;
      }
      if (request.target() != "/say") {
        return Reply(http::status::not_found, "POST a line to /say, or open a WebSocket at /");
      }
      if (request.method() != http::verb::post) {
        return Reply(http::status::method_not_allowed, "/say takes POST (the body is the line)");
      }
      const std::string refused = server->on_line(std::move(request.body()));
      if (!refused.empty()) return Reply(http::status::bad_request, refused);
      Reply(http::status::accepted, "");
    }
    void Reply(http::status status, const std::string& error) {
      response.version(11);
      response.result(status);
      response.set(http::field::content_type, "application/json");
      response.keep_alive(false);
      response.body() = error.empty() ? "{\"queued\":true}\n"
                                      : "{\"error\":\"" + Client::EscapedJson(error) + "\"}\n";
      response.prepare_payload();
      http::async_write(stream, response, [self = shared_from_this()](beast::error_code, size_t) {
        beast::error_code ignored;
        self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
      });
    }
  };

  void Accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // the acceptor closed: the server is stopping
      std::make_shared<Request>(this, std::move(socket))->Start();
      Accept();
    });
  }

  void Broadcast(std::shared_ptr<const Message> message) {
    asio::post(io, [this, message = std::move(message)] {
      // A copy: a client that fails while queueing removes itself from the set.
      const std::vector<std::shared_ptr<Client>> now(clients.begin(), clients.end());
      for (const auto& client : now) client->Queue(message);
    });
  }
};

WebSocketServer::WebSocketServer(const Endpoint& at, size_t max_line_bytes, std::string hello,
                                 LineHandler on_line)
    : impl_(std::make_unique<Impl>()) {
  impl_->max_line_bytes = max_line_bytes;
  impl_->hello = std::move(hello);
  impl_->on_line = std::move(on_line);
  const std::string where = "live server " + at.host + ":" + std::to_string(at.port);
  beast::error_code ec;
  const asio::ip::address address =
      asio::ip::make_address(at.host == "localhost" ? "127.0.0.1" : at.host, ec);
  if (ec) throw Error(where + ": '" + at.host + "' is not an IP address");
  const tcp::endpoint endpoint(address, static_cast<uint16_t>(at.port));
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw Error(where + ": cannot listen there: " + ec.message() +
                (ec == asio::error::address_in_use
                     ? " (another program has the port; choose another with --ws)"
                     : ""));
  }
  impl_->port = impl_->acceptor.local_endpoint().port();
  impl_->Accept();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

WebSocketServer::~WebSocketServer() {
  // Let the queued messages go out (a bounded wait), then stop.
  for (int i = 0; i < 200 && impl_->max_backlog > 0 && impl_->client_count > 0; ++i) {
    std::promise<size_t> backlog;
    std::future<size_t> f = backlog.get_future();
    asio::post(impl_->io, [&] {
      size_t most = 0;
      for (const auto& c : impl_->clients) most = std::max(most, c->queue.size());
      impl_->max_backlog = most;
      backlog.set_value(most);
    });
    if (f.get() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  asio::post(impl_->io, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    const std::vector<std::shared_ptr<Impl::Client>> now(impl_->clients.begin(),
                                                         impl_->clients.end());
    for (const auto& client : now) {
      client->ws.async_close(websocket::close_code::going_away, [client](beast::error_code) {});
    }
  });
  // The closes get a moment to be written, then the loop stops.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  impl_->io.stop();
  impl_->thread.join();
}

int WebSocketServer::port() const { return impl_->port; }

void WebSocketServer::SendText(std::string message) {
  auto m = std::make_shared<Impl::Message>();
  m->text = std::move(message);
  impl_->Broadcast(std::move(m));
}

void WebSocketServer::SendBinary(std::vector<uint8_t> message) {
  auto m = std::make_shared<Impl::Message>();
  m->binary = std::move(message);
  m->is_binary = true;
  impl_->Broadcast(std::move(m));
}

size_t WebSocketServer::clients() const { return impl_->client_count; }

size_t WebSocketServer::backlog() const { return impl_->max_backlog; }

}  // namespace facies::live_internal
