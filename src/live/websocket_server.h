// The live server's one TCP port (private to live): WebSocket clients get every broadcast
// message in order and may send lines to say; POST /say takes a line over plain HTTP. Boost.Beast
// on one I/O thread; nothing of Boost reaches the public headers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "facies/live/endpoint.h"

namespace facies::live_internal {

class WebSocketServer {
 public:
  // Takes a line (from a WebSocket text message or a POST /say body); returns "" when it is
  // accepted, else the reason it is refused (sent back to the client).
  using LineHandler = std::function<std::string(std::string line)>;
  // Listens on `at` (port 0: ephemeral). `hello` is sent to each client first. Bodies and
  // messages over max_line_bytes are refused. Throws facies::Error naming the address when the
  // port cannot be had.
  WebSocketServer(const Endpoint& at, size_t max_line_bytes, std::string hello,
                  LineHandler on_line);
  ~WebSocketServer();
  WebSocketServer(const WebSocketServer&) = delete;
  WebSocketServer& operator=(const WebSocketServer&) = delete;

  int port() const;
  // To every WebSocket client, in the order of the calls. Thread-safe.
  void SendText(std::string message);
  void SendBinary(std::vector<uint8_t> message);
  // WebSocket clients connected now.
  size_t clients() const;
  // Messages queued to clients and not yet written (the largest client queue).
  size_t backlog() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace facies::live_internal
