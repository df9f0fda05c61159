#include "net/broker_url.h"

#include <cctype>

#include "core/error.h"

namespace mars::net {

namespace {

constexpr const char* kScheme = "mqtt://";

[[noreturn]] void refuse(const std::string& url, const std::string& what) {
  throw UsageError("broker URL '" + url + "': " + what + " (expected mqtt://HOST:PORT)");
}

bool is_host_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
}

}  // namespace

BrokerUrl parse_broker_url(const std::string& url) {
  const std::string scheme(kScheme);
  if (url.compare(0, scheme.size(), scheme) != 0) {
    const std::size_t colon = url.find("://");
    refuse(url, colon == std::string::npos ? "no scheme"
                                           : "the scheme is '" + url.substr(0, colon) +
                                                 "', not mqtt (TLS is not supported)");
  }
  const std::string rest = url.substr(scheme.size());
  if (rest.find('/') != std::string::npos) refuse(url, "a broker URL has no path");
  if (rest.find('@') != std::string::npos) refuse(url, "user names are not supported");
  if (rest.find('[') != std::string::npos) refuse(url, "IPv6 addresses are not supported");

  BrokerUrl parsed;
  parsed.text = url;
  const std::size_t colon = rest.find(':');
  parsed.host = rest.substr(0, colon);
  if (parsed.host.empty()) refuse(url, "the host is empty");
  for (char c : parsed.host)
    if (!is_host_char(c)) refuse(url, std::string("the host has a '") + c + "'");
  if (colon == std::string::npos) return parsed;

  const std::string port = rest.substr(colon + 1);
  if (port.empty()) refuse(url, "the port is empty");
  if (port.size() > 5) refuse(url, "the port '" + port + "' is not in 1..65535");
  for (char c : port)
    if (!std::isdigit(static_cast<unsigned char>(c)))
      refuse(url, "the port '" + port + "' is not a number");
  parsed.port = std::stoi(port);
  if (parsed.port < 1 || parsed.port > 65535)
    refuse(url, "the port '" + port + "' is not in 1..65535");
  return parsed;
}

}  // namespace mars::net
