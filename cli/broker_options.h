// What `mars agent` and `mars simulate --broker` share about the broker: the MQTT options of
// one party (its credentials resolved for its name), who may talk in its team, and the
// transport's counts for reports.
#pragma once

#ifdef MARS_HAVE_MQTT
#include <fmt/format.h>

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "net/broker_url.h"
#include "net/mqtt_transport.h"
#include "reactive/execution/agent_options.h"

namespace mars::cli {

struct BrokerFlags;

// Throws UsageError for credentials that cannot be read or do not fit the URL.
net::MqttOptions mqtt_options(const BrokerFlags& flags, const std::string& me,
                              std::vector<std::string> parties);
// Control and every party of the team: whose messages a party takes.
std::vector<std::string> talking_parties(const reactive::AgentOptions& options);
std::string counts_text(const net::TransportCounts& counts);
nlohmann::json counts_json(const net::TransportCounts& counts);

}  // namespace mars::cli
#endif
