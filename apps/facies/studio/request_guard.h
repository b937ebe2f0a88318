// Who may talk to the studio: the checks every request passes before it is routed
// (docs/architecture.md, "The studio": the security model).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace facies::studio {

class RequestGuard {
 public:
  // `hosts`: the host names the server answers to (127.0.0.1, localhost, [::1], and --host's);
  // `any_host`: --host is a wildcard address (0.0.0.0, ::), so every Host is let through to the
  // token check. `token`: required on every request when not empty.
  RequestGuard(std::vector<std::string> hosts, int port, bool any_host, std::string token);

  // Empty when the request may go on, else why it is refused (a 403). The Host header must
  // name this server (a DNS-rebinding page sends its own name); an Origin header must be this
  // server's own (a page of another site may send requests, never read or change anything);
  // Sec-Fetch-Site, when the browser sends it, must not be cross-site; and with a token, the
  // request carries it as the X-Facies-Token header, the token query parameter or the
  // facies_token cookie.
  std::string Refusal(const std::string& method, const std::string& host, const std::string& origin,
                      const std::string& fetch_site, const std::string& header_token,
                      const std::string& query_token, const std::string& cookie) const;

  const std::string& token() const { return token_; }

 private:
  bool KnownHost(const std::string& host) const;
  std::vector<std::string> hosts_;
  int port_;
  bool any_host_;
  std::string token_;
};

// 32 hex digits from std::random_device (128 bits).
std::string RandomToken();

}  // namespace facies::studio
