// The broker options of `mars agent` and `mars simulate --broker`, and how a spawned agent
// gets the same ones.
#include "cli/broker_options.h"

#include <nlohmann/json.hpp>

#include "cli/party_options.h"

namespace mars::cli {

void add_broker_options(CLI::App& sub, BrokerFlags& flags) {
  sub.add_option("--team", flags.team, "The team's topic name on the broker (default mars)");
  sub.add_option("--broker-ca", flags.ca_file,
                 "mqtts: the CA file of the broker's certificate (env MARS_BROKER_CA; default: "
                 "the system's CAs)");
  sub.add_option("--broker-cert", flags.cert_file,
                 "mqtts: this party's certificate (env MARS_BROKER_CERT; {name}: its name)");
  sub.add_option("--broker-key", flags.key_file,
                 "mqtts: the key of --broker-cert (env MARS_BROKER_KEY)");
  sub.add_option("--broker-password-file", flags.password_file,
                 "The password on the first line; the user name is the party's name (env "
                 "MARS_BROKER_PASSWORD_FILE, or the password itself in MARS_BROKER_PASSWORD)");
}

std::vector<std::string> broker_arguments(const BrokerFlags& given) {
  std::vector<std::string> args = {"--broker", given.url, "--team", given.team};
#ifdef MARS_HAVE_MQTT
  const net::CredentialFlags flags =
      net::with_environment({given.ca_file, given.cert_file, given.key_file, given.password_file});
  const std::pair<const char*, std::string> options[] = {
      {"--broker-ca", flags.ca_file},
      {"--broker-cert", flags.cert_file},
      {"--broker-key", flags.key_file},
      {"--broker-password-file", flags.password_file}};
  for (const auto& [option, value] : options)
    if (!value.empty()) args.insert(args.end(), {option, value});
#endif
  return args;
}

#ifdef MARS_HAVE_MQTT
net::MqttOptions mqtt_options(const BrokerFlags& flags, const std::string& me,
                              std::vector<std::string> parties) {
  net::MqttOptions o;
  o.broker_url = flags.url;
  o.team = flags.team;
  o.me = me;
  o.parties = std::move(parties);
  o.credentials = net::resolve_credentials(
      {flags.ca_file, flags.cert_file, flags.key_file, flags.password_file}, me,
      net::parse_broker_url(flags.url).tls);
  return o;
}

std::vector<std::string> talking_parties(const reactive::AgentOptions& options) {
  std::vector<std::string> names = {reactive::kControlName};
  for (const reactive::Party& p : reactive::parties_of(options)) names.push_back(p.name);
  return names;
}

std::string counts_text(const net::TransportCounts& c) {
  return fmt::format(
      "sent {}, received {}, second copies dropped {}, ignored: {} forged, {} from strangers, {} "
      "malformed; reconnected {} times",
      c.sent, c.received, c.duplicates, c.forged, c.outsiders, c.malformed, c.reconnects);
}

nlohmann::json counts_json(const net::TransportCounts& c) {
  return {{"sent", c.sent},           {"received", c.received},    {"duplicates", c.duplicates},
          {"gaps", c.gaps},           {"forged", c.forged},        {"outsiders", c.outsiders},
          {"malformed", c.malformed}, {"reconnects", c.reconnects}};
}
#endif

}  // namespace mars::cli
