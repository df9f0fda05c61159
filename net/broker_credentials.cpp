#include "net/broker_credentials.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>

#include "core/error.h"

namespace mars::net {

namespace {

std::string from_environment(const char* variable) {
  const char* value = std::getenv(variable);
  return value ? value : "";
}

std::string for_party(std::string file, const std::string& party) {
  for (std::size_t at; (at = file.find("{name}")) != std::string::npos;) file.replace(at, 6, party);
  return file;
}

void check_readable(const std::string& what, const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError(fmt::format("{} '{}' cannot be read", what, file));
}

// The first line of the file, without its line end.
std::string read_password(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw UsageError(fmt::format("the broker password file '{}' cannot be read", file));
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.empty())
    throw UsageError(
        fmt::format("the broker password file '{}' has no password on its first line", file));
  return line;
}

}  // namespace

CredentialFlags with_environment(CredentialFlags flags) {
  if (flags.ca_file.empty()) flags.ca_file = from_environment("MARS_BROKER_CA");
  if (flags.cert_file.empty()) flags.cert_file = from_environment("MARS_BROKER_CERT");
  if (flags.key_file.empty()) flags.key_file = from_environment("MARS_BROKER_KEY");
  if (flags.password_file.empty())
    flags.password_file = from_environment("MARS_BROKER_PASSWORD_FILE");
  return flags;
}

BrokerCredentials resolve_credentials(const CredentialFlags& given, const std::string& party,
                                      bool tls) {
  const CredentialFlags flags = with_environment(given);
  BrokerCredentials out;
  out.ca_file = for_party(flags.ca_file, party);
  out.cert_file = for_party(flags.cert_file, party);
  out.key_file = for_party(flags.key_file, party);
  if (out.cert_file.empty() != out.key_file.empty())
    throw UsageError("a client certificate needs both --broker-cert and --broker-key");
  if (!tls && (!out.ca_file.empty() || !out.cert_file.empty()))
    throw UsageError(
        "--broker-ca, --broker-cert and --broker-key are for TLS: give the broker as "
        "mqtts://HOST:PORT");
  if (!out.ca_file.empty()) check_readable("the CA file (--broker-ca)", out.ca_file);
  if (!out.cert_file.empty())
    check_readable("the client certificate (--broker-cert)", out.cert_file);
  if (!out.key_file.empty()) check_readable("the client key (--broker-key)", out.key_file);
  if (!flags.password_file.empty()) {
    out.password = read_password(for_party(flags.password_file, party));
  } else {
    out.password = from_environment("MARS_BROKER_PASSWORD");
  }
  if (!out.password.empty()) out.username = party;
  return out;
}

}  // namespace mars::net
