// A mosquitto broker of the test's own, on a free loopback port, with its persistence in a
// temporary directory: tests of net/ (and any that want a broker) start one per test case.
// When the mosquitto binary is not installed, binary() is empty and tests skip.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>

#include "tests/support/test_support.h"

namespace mars::test {

class TestBroker {
 public:
  // `mosquitto` on the PATH, else /usr/sbin/mosquitto (where Debian puts it); or nullopt.
  static std::optional<std::filesystem::path> binary();
  // A loopback port nobody listens on now (bound to port 0, then released).
  static int free_port();

  // Starts the broker and waits (at most 5 s) until it accepts connections; throws
  // std::runtime_error with its log when it does not come up.
  TestBroker();
  ~TestBroker();
  TestBroker(const TestBroker&) = delete;
  TestBroker& operator=(const TestBroker&) = delete;

  int port() const { return port_; }
  std::string url() const;  // mqtt://127.0.0.1:PORT

  // SIGTERM, as a service manager would: the broker saves its state and ends (bounded wait,
  // then SIGKILL).
  void stop();
  // Starts it again on the same port; with `forget`, without what it saved (retained
  // messages, sessions, queued messages).
  void restart(bool forget = false);
  std::string log() const;  // what the broker logged

 private:
  void start();

  TempDir dir_;
  std::filesystem::path binary_;
  int port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace mars::test
