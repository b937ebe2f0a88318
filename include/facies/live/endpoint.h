// A network endpoint given on the command line or in options: "host:port".
#pragma once

#include <string>
#include <string_view>

namespace facies {

struct Endpoint {
  std::string host = "127.0.0.1";  // a dotted IPv4 address or "localhost"
  int port = 0;
};

// Reads "host:port" or ":port"/"port" (host 127.0.0.1). Throws facies::Error naming `field` when
// the port is not a number in [min_port, 65535] or the host is not an IPv4 address.
Endpoint ParseEndpoint(std::string_view text, std::string_view field, int min_port = 1);

}  // namespace facies
