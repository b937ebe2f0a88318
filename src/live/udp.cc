#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "facies/core/error.h"
#include "facies/live/endpoint.h"
#include "facies/live/livelink_receiver.h"
#include "udp_sender.h"

namespace facies {
namespace {

sockaddr_in UdpAddress(const Endpoint& e, const std::string& what) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(e.port));
  const std::string host = e.host == "localhost" ? "127.0.0.1" : e.host;
  if (inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    throw Error(what + ": '" + e.host + "' is not an IPv4 address");
  }
  return address;
}

}  // namespace

Endpoint ParseEndpoint(std::string_view text, std::string_view field, int min_port) {
  Endpoint e;
  const size_t colon = text.rfind(':');
  std::string_view port = text;
  if (colon != std::string_view::npos) {
    if (colon > 0) e.host = std::string(text.substr(0, colon));
    port = text.substr(colon + 1);
  }
  int value = -1;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || end != port.data() + port.size() || value < min_port || value > 65535) {
    throw Error(std::string(field) + ": '" + std::string(text) + "': the port must be a number " +
                "from " + std::to_string(min_port) + " to 65535 (HOST:PORT)");
  }
  e.port = value;
  UdpAddress(e, std::string(field));  // the host is checked here, once
  return e;
}

namespace live_internal {

UdpSender::UdpSender(const Endpoint& to, const char* what) {
  const std::string where = std::string(what) + " " + to.host + ":" + std::to_string(to.port);
  const sockaddr_in address = UdpAddress(to, where);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw Error(where + ": cannot make a UDP socket: " + std::strerror(errno));
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int e = errno;
    ::close(fd_);
    throw Error(where + ": " + std::strerror(e));
  }
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::Send(std::span<const uint8_t> bytes) {
  // A listener that is not there yet answers with ICMP, which a connected socket reports on the
  // next send as ECONNREFUSED: that packet is lost as UDP loses any, and sending goes on.
  return ::send(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT | MSG_NOSIGNAL) ==
         static_cast<ssize_t>(bytes.size());
}

}  // namespace live_internal

LiveLinkReceiver::LiveLinkReceiver(const std::string& host, int port) {
  const std::string where = "Live Link input " + host + ":" + std::to_string(port);
  if (port < 0 || port > 65535) throw Error(where + ": the port must be from 0 to 65535");
  const sockaddr_in address = UdpAddress({host, port}, where);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw Error(where + ": cannot make a UDP socket: " + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int e = errno;
    ::close(fd_);
    throw Error(where + ": cannot listen there: " + std::strerror(e) +
                (e == EADDRINUSE ? " (another program has the port; choose another)" : ""));
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  port_ = ntohs(bound.sin_port);
  // Larger than any packet, so that an oversize datagram is seen as such, not cut to size.
  buffer_.resize(kLiveLinkMaxPacketBytes + 1024);
}

LiveLinkReceiver::~LiveLinkReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<LiveLinkFrame> LiveLinkReceiver::Receive(double timeout_seconds, std::string* error) {
  if (error != nullptr) error->clear();
  pollfd p{fd_, POLLIN, 0};
  const int timeout_ms = static_cast<int>(std::ceil(std::max(0.0, timeout_seconds) * 1000.0));
  const int ready = ::poll(&p, 1, timeout_ms);
  if (ready <= 0) return std::nullopt;
  const ssize_t n = ::recv(fd_, buffer_.data(), buffer_.size(), MSG_TRUNC);
  if (n < 0) return std::nullopt;
  ++received_;
  bytes_ += n;
  try {
    if (static_cast<size_t>(n) > buffer_.size()) {
      throw Error("Live Link packet: " + std::to_string(n) + " bytes, at most " +
                  std::to_string(kLiveLinkMaxPacketBytes) + " expected");
    }
    return DecodeLiveLinkPacket({buffer_.data(), static_cast<size_t>(n)});
  } catch (const Error& e) {
    ++malformed_;
    if (error != nullptr) *error = e.what();
    return std::nullopt;
  }
}

}  // namespace facies
