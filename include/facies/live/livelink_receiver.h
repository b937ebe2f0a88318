// Receiving Live Link Face packets over UDP (an iPhone's Live Link Face app, or facies live):
// each datagram decoded; a malformed one is counted and skipped with its reason, never fatal.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "facies/live/livelink_packet.h"

namespace facies {

class LiveLinkReceiver {
 public:
  // Binds a UDP socket on host:port (port 0: an ephemeral port, see port()). Throws
  // facies::Error naming the address when it cannot (a port in use, an address not here).
  LiveLinkReceiver(const std::string& host, int port);
  ~LiveLinkReceiver();
  LiveLinkReceiver(const LiveLinkReceiver&) = delete;
  LiveLinkReceiver& operator=(const LiveLinkReceiver&) = delete;

  int port() const { return port_; }
  // Waits up to timeout_seconds for a packet. A well-formed one is returned; a malformed one
  // is counted (malformed()), its reason kept in *error (when given), and nullopt returned; so is
  // nothing arriving in time (with *error cleared).
  std::optional<LiveLinkFrame> Receive(double timeout_seconds, std::string* error = nullptr);
  int64_t received() const { return received_; }
  int64_t malformed() const { return malformed_; }
  int64_t bytes() const { return bytes_; }  // of every datagram, well-formed or not

 private:
  int fd_ = -1;
  int port_ = 0;
  int64_t received_ = 0, malformed_ = 0, bytes_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace facies
