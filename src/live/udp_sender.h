// A UDP socket connected to one endpoint, for the Live Link packets (private to live).
#pragma once

#include <cstdint>
#include <span>

#include "facies/live/endpoint.h"

namespace facies::live_internal {

class UdpSender {
 public:
  // Throws facies::Error naming `what` and the endpoint when the socket cannot be made.
  UdpSender(const Endpoint& to, const char* what);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  // Sends one datagram; false when the system refused it (no listener yet is not an error for
  // UDP, a full buffer is counted by the caller).
  bool Send(std::span<const uint8_t> bytes);

 private:
  int fd_ = -1;
};

}  // namespace facies::live_internal
