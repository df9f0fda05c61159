// The Transport between processes: each party (Control, an agent, a planning agent) is a
// client of one MQTT broker, and the team's messages travel on its topics (net/topics.h,
// docs/messages.md "Over MQTT"), QoS 1, through libmosquitto (loaded when the first
// transport is made: net/mosquitto_api.h).
//
// The broker may restart: the client id is stable and the session persistent, so the
// broker keeps the subscriptions and the messages queued for a party that is away, and the
// client reconnects by itself. QoS 1 may deliver a message twice; the second copy (same id)
// is dropped.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reactive/transport/messages.h"

namespace mars::net {

struct MqttOptions {
  std::string broker_url = "mqtt://localhost:1883";
  std::string team;  // the topics' second level: several teams can share a broker
  std::string me;    // this party's name
  // Also receive every message on the team's topics (Control, for its log): they reach
  // `log`, only those to `me` or "all" reach receive().
  bool observe_all = false;
  // Called for each message this party sees, in the order the broker delivered them (with
  // observe_all: every message of the team, this party's own sends included). It runs on
  // the network thread: it must not wait for a message, and must not share unguarded data
  // with the thread that calls receive().
  std::function<void(const reactive::Message&)> log;
  std::chrono::milliseconds connect_timeout{5000};
  // How long the broker waits, silent, before it says this party is down (its last will);
  // a process that dies closes its socket, which the broker notices at once. libmosquitto
  // takes 5 s or more.
  std::chrono::seconds keepalive{5};
};

class MqttTransport : public reactive::Transport {
 public:
  // Connects, subscribes and says "up". Throws UsageError for a bad URL, team or name, and
  // UnavailableError naming the URL when no broker answers within connect_timeout.
  explicit MqttTransport(MqttOptions options);
  // Says "down", waits (a bounded time) for what it sent to reach the broker, disconnects.
  ~MqttTransport() override;
  MqttTransport(const MqttTransport&) = delete;
  MqttTransport& operator=(const MqttTransport&) = delete;

  // Publishes to the addressee's topic; while the broker is away the message waits in the
  // client and goes when it is back. Thread-safe.
  void send(reactive::Message message) override;
  // `me` must be this transport's party (one transport per party).
  std::optional<reactive::Message> receive(const std::string& me,
                                           std::chrono::milliseconds timeout) override;
  // Whether the last presence seen for `name` said "up".
  bool present(const std::string& name) const override;
  // Waits until every one of `names` is present; false when the timeout came first.
  bool wait_for_presence(const std::vector<std::string>& names,
                         std::chrono::milliseconds timeout) const;

  const std::string& me() const;

 private:
  class Client;  // the libmosquitto side (net/mqtt_transport.cpp)
  std::unique_ptr<Client> client_;
};

}  // namespace mars::net
