// Where the broker is: `mqtt://HOST[:PORT]` or, over TLS, `mqtts://HOST[:PORT]`, the forms
// every MQTT tool takes.
#pragma once

#include <string>

namespace mars::net {

struct BrokerUrl {
  std::string host;  // a host name or an IPv4 address
  int port = 1883;   // MQTT's registered port when the URL gives none (8883 for mqtts)
  bool tls = false;  // mqtts://
  std::string text;  // the URL as given, for messages
};

// Throws UsageError naming the URL and what is wrong with it: another scheme, no host, a
// port that is not a number in 1..65535, a path, or a user name (credentials never go in
// the URL: see net/broker_credentials.h).
BrokerUrl parse_broker_url(const std::string& url);

}  // namespace mars::net
