// Who a party is to the broker: the CA that signs the broker's certificate (mqtts://), a
// client certificate, and a password. The user name is always the party's name: the
// broker's ACL binds what a client may publish to its user name (docs/messages.md,
// "Who may talk"), so a party can only ever speak as itself.
//
// Secrets never come from the command line (it is visible to every user of the machine in
// /proc): a password is read from a file or from the environment. A file name may hold
// `{name}`, replaced by the party's name, so that `mars simulate --spawn` can give each
// agent its own files with one option.
#pragma once

#include <string>

namespace mars::net {

// As given on the command line (or the environment): file names, not secrets.
struct CredentialFlags {
  std::string ca_file;        // --broker-ca, MARS_BROKER_CA
  std::string cert_file;      // --broker-cert, MARS_BROKER_CERT
  std::string key_file;       // --broker-key, MARS_BROKER_KEY
  std::string password_file;  // --broker-password-file, MARS_BROKER_PASSWORD_FILE
};

// What the client uses, resolved for one party.
struct BrokerCredentials {
  std::string ca_file;    // empty: the system's CAs (mqtts://), none (mqtt://)
  std::string cert_file;  // with key_file: a client certificate
  std::string key_file;
  std::string username;  // set when there is a password
  std::string password;
  bool empty() const { return cert_file.empty() && password.empty() && ca_file.empty(); }
};

// The flags, completed from the environment (a flag wins over its variable), `{name}`
// replaced by `party`, the password read from its file (its first line) or taken from
// MARS_BROKER_PASSWORD. Throws UsageError naming the file that cannot be read, a
// certificate without its key (or the reverse), or TLS files with a broker URL that is
// not mqtts://.
BrokerCredentials resolve_credentials(const CredentialFlags& flags, const std::string& party,
                                      bool tls);

// `flags` with the environment's values filled in where a flag is empty: what a spawned
// agent is given, so that it resolves the same files for its own name.
CredentialFlags with_environment(CredentialFlags flags);

}  // namespace mars::net
