// The Transport between processes: each party (Control, an agent, a planning agent) is a
// client of one MQTT broker, and the team's messages travel on its topics (net/topics.h,
// docs/messages.md "Over MQTT"), QoS 1, through libmosquitto (loaded when the first
// transport is made: net/mosquitto_api.h).
//
// Who may talk: over mqtts:// with a CA, a client certificate or a password
// (net/broker_credentials.h), a broker whose ACL binds each user to the topics of its name;
// and this side drops what the ACL cannot see: a message whose `from` is not the party
// whose topic it came on, and a message from a party that is not of the team.
//
// A long day: the broker may restart (stable session per life, persistent: the broker keeps
// a party's subscriptions and queued messages while it is away, and the client reconnects
// by itself); a party may restart (a new session: its ids count from #1 again and are not
// copies); a party may be cut off (heartbeats: net/liveness.h); two parties may claim one
// name (the second is refused before it joins).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "net/broker_credentials.h"
#include "reactive/transport/messages.h"

namespace mars::net {

struct MqttOptions {
  std::string broker_url = "mqtt://localhost:1883";  // or mqtts://
  std::string team;  // the topics' second level: several teams can share a broker
  std::string me;    // this party's name (and its user name on the broker)
  BrokerCredentials credentials;
  // The parties whose messages it takes (the team's and control; "world" is Control's);
  // empty: anyone's.
  std::vector<std::string> parties;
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
  // takes 5 s or more. The heartbeats tell the parties much sooner (net/liveness.h).
  std::chrono::seconds keepalive{5};
};

// What a transport saw, for reports: every counter since it started.
struct TransportCounts {
  long long sent = 0;
  long long received = 0;    // delivered (to receive() or, with observe_all, to the log)
  long long duplicates = 0;  // second copies dropped
  long long gaps = 0;        // with observe_all: ids skipped, not (yet) seen: lost on the way
  long long forged = 0;      // `from` is not the party of the topic
  long long outsiders = 0;   // from a party not of the team
  long long malformed = 0;
  long long reconnects = 0;
};

class MqttTransport : public reactive::Transport {
 public:
  // Connects, subscribes and says "up". Throws UsageError for a bad URL, team or name,
  // UnavailableError naming the URL when no broker answers within connect_timeout, and
  // RefusedError when the broker refuses the credentials or another party of this name is
  // alive in the team.
  explicit MqttTransport(MqttOptions options);
  // Says "down", waits (a bounded time) for what it sent to reach the broker, disconnects,
  // and has the broker forget this life's session.
  ~MqttTransport() override;
  MqttTransport(const MqttTransport&) = delete;
  MqttTransport& operator=(const MqttTransport&) = delete;

  // Publishes to the addressee's topic; while the broker is away the message waits in the
  // client and goes when it is back. Thread-safe.
  void send(reactive::Message message) override;
  // `me` must be this transport's party (one transport per party).
  std::optional<reactive::Message> receive(const std::string& me,
                                           std::chrono::milliseconds timeout) override;
  // Up, and heard from within the heartbeat bound (net/liveness.h).
  bool present(const std::string& name) const override;
  // The session of `name`'s presence: another one when it restarted.
  std::string life_of(const std::string& name) const override;
  // Waits until every one of `names` is present; false when the timeout came first.
  bool wait_for_presence(const std::vector<std::string>& names,
                         std::chrono::milliseconds timeout) const;
  // Another party of this name joined after this one (this one was cut off, or both
  // started at once): the name is the later one's, and this party must leave.
  bool displaced() const;

  const std::string& me() const;
  const std::string& session() const;  // this life's
  TransportCounts counts() const;

 private:
  class Client;  // the libmosquitto side (net/mqtt_transport.cpp)
  std::unique_ptr<Client> client_;
};

}  // namespace mars::net
