// A mosquitto broker of the test's own, on a free loopback port, with its persistence in a
// temporary directory: tests of net/ (and any that want a broker) start one per test case.
// When the mosquitto binary is not installed, binary() is empty and tests skip.
//
// The secure variant is the broker of docs/messages.md ("Who may talk"): a TLS listener,
// no anonymous clients, passwords (or client certificates whose CN is the user name), and
// the ACL that binds each user to the topics of its name. Its CA, the broker's certificate
// and each user's are made by the test with `openssl` (EC keys, a day's validity).
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace mars::test {

struct BrokerSecurity {
  std::string team = "t";            // the ACL's team
  std::vector<std::string> users;    // each has the password "<user>-secret" and a certificate
  bool client_certificates = false;  // a certificate instead of a password (its CN is the user)
};

class TestBroker {
 public:
  // `mosquitto` on the PATH, else /usr/sbin/mosquitto (where Debian puts it); or nullopt.
  static std::optional<std::filesystem::path> binary();
  // What the secure variant needs besides: `openssl` and `mosquitto_passwd`.
  static bool can_secure();
  // A loopback port nobody listens on now (bound to port 0, then released).
  static int free_port();

  // Starts the broker and waits (at most 5 s) until it accepts connections; throws
  // std::runtime_error with its log when it does not come up.
  TestBroker();
  explicit TestBroker(const BrokerSecurity& security);
  ~TestBroker();
  TestBroker(const TestBroker&) = delete;
  TestBroker& operator=(const TestBroker&) = delete;

  int port() const { return port_; }
  std::string url() const;  // mqtt://127.0.0.1:PORT, or mqtts:// for the secure variant

  // The secure variant's files (in its temporary directory).
  std::filesystem::path ca_file() const { return dir_ / "ca.crt"; }
  std::filesystem::path cert_file(const std::string& user) const { return dir_ / (user + ".crt"); }
  std::filesystem::path key_file(const std::string& user) const { return dir_ / (user + ".key"); }
  std::filesystem::path password_file(const std::string& user) const {
    return dir_ / (user + ".pw");
  }
  static std::string password_of(const std::string& user) { return user + "-secret"; }

  // SIGTERM, as a service manager would: the broker saves its state and ends (bounded wait,
  // then SIGKILL).
  void stop();
  // Starts it again on the same port; with `forget`, without what it saved (retained
  // messages, sessions, queued messages).
  void restart(bool forget = false);
  std::string log() const;  // what the broker logged

 private:
  void configure(const std::string& extra);
  void make_certificates(const BrokerSecurity& security);
  void start();

  TempDir dir_;
  std::filesystem::path binary_;
  int port_ = 0;
  bool tls_ = false;
  pid_t pid_ = -1;
};

}  // namespace mars::test
