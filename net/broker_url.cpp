#include "net/broker_url.h"

#include <cctype>

#include "core/error.h"

namespace mars::net {

namespace {

[[noreturn]] void refuse(const std::string& url, const std::string& what) {
  throw UsageError("broker URL '" + url + "': " + what +
                   " (expected mqtt://HOST:PORT or mqtts://HOST:PORT)");
}

bool is_host_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
}

}  // namespace

BrokerUrl parse_broker_url(const std::string& url) {
  BrokerUrl parsed;
  parsed.text = url;
  const std::size_t colon_slashes = url.find("://");
  if (colon_slashes == std::string::npos) refuse(url, "no scheme");
  const std::string scheme = url.substr(0, colon_slashes);
  if (scheme == "mqtts") {
    parsed.tls = true;
    parsed.port = 8883;
  } else if (scheme != "mqtt") {
    refuse(url, "the scheme is '" + scheme + "', not mqtt or mqtts");
  }
  const std::string rest = url.substr(colon_slashes + 3);
  if (rest.find('/') != std::string::npos) refuse(url, "a broker URL has no path");
  if (rest.find('@') != std::string::npos)
    refuse(url,
           "no user name in the URL: the user name is the party's name, its password comes "
           "from --broker-password-file or MARS_BROKER_PASSWORD");
  if (rest.find('[') != std::string::npos) refuse(url, "IPv6 addresses are not supported");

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
