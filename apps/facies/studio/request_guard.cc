#include "studio/request_guard.h"

#include <random>

namespace facies::studio {

namespace {

// Compares without stopping at the first difference, so that timing says nothing of the token.
bool SameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

// The value of one cookie in a Cookie header ("a=1; facies_token=..."), or empty.
std::string CookieValue(const std::string& cookies, const std::string& name) {
  size_t at = 0;
  while (at < cookies.size()) {
    while (at < cookies.size() && (cookies[at] == ' ' || cookies[at] == ';')) ++at;
    const size_t end = std::min(cookies.find(';', at), cookies.size());
    const std::string item = cookies.substr(at, end - at);
    if (item.size() > name.size() && item.compare(0, name.size(), name) == 0 &&
        item[name.size()] == '=') {
      return item.substr(name.size() + 1);
    }
    at = end;
  }
  return {};
}

}  // namespace

RequestGuard::RequestGuard(std::vector<std::string> hosts, int port, bool any_host,
                           std::string token)
    : hosts_(std::move(hosts)), port_(port), any_host_(any_host), token_(std::move(token)) {}

bool RequestGuard::KnownHost(const std::string& host) const {
  const std::string port = ":" + std::to_string(port_);
  for (const std::string& name : hosts_) {
    if (host == name + port) return true;
  }
  return any_host_ && !host.empty();
}

std::string RequestGuard::Refusal(const std::string& method, const std::string& host,
                                  const std::string& origin, const std::string& fetch_site,
                                  const std::string& header_token, const std::string& query_token,
                                  const std::string& cookie) const {
  (void)method;
  if (!KnownHost(host)) {
    return "Host '" + host.substr(0, 100) +
           "' is not this server's (the studio answers only to its own address)";
  }
  if (!origin.empty() && origin != "http://" + host) {
    return "Origin '" + origin.substr(0, 100) + "' is not this server's (no cross-site requests)";
  }
  if (fetch_site == "cross-site" || fetch_site == "same-site") {
    return "Sec-Fetch-Site '" + fetch_site + "': no cross-site requests";
  }
  if (!token_.empty() && !SameSecret(header_token, token_) && !SameSecret(query_token, token_) &&
      !SameSecret(CookieValue(cookie, "facies_token"), token_)) {
    return "missing or wrong token (open the address the studio printed, with its ?token=)";
  }
  return {};
}

std::string RandomToken() {
  std::random_device device;
  static const char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    uint32_t bits = device();
    for (int j = 0; j < 8; ++j, bits >>= 4) token += kHex[bits & 15];
  }
  return token;
}

}  // namespace facies::studio
