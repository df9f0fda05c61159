// One client connection to an MQTT broker through libmosquitto, with its own network thread:
// what the team's bus (net/mqtt_transport.h) and the executors of `mars run`
// (net/mqtt_executors.h) both are underneath. It makes the client (its id, session,
// credentials, last will), subscribes at every connection and waits for the broker to
// acknowledge that, publishes with the acknowledgements counted (so that a leave can wait
// for what it sent), and tears the client down. A publish the client cannot take throws;
// while the broker is away a QoS 1 message waits in the client and goes when it is back.
// (Joining a team, net/join.h, probes with short connections of its own on the caller's
// thread.)
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "net/broker_credentials.h"
#include "net/broker_url.h"

struct mosquitto;
struct mosquitto_message;

namespace mars::net {

struct MosquittoApi;

class MqttConnection {
 public:
  struct Will {
    std::string topic, payload;
  };
  struct Options {
    BrokerUrl url;
    std::string client_id;
    bool clean_session = true;
    BrokerCredentials credentials;  // empty: none
    std::optional<Will> will;       // retained, QoS 1
    int keepalive_s = 5;
    // Seconds between tries to reconnect (libmosquitto counts whole seconds); nullopt: its
    // default.
    std::optional<std::pair<unsigned, unsigned>> reconnect_delay;
    std::vector<std::string> subscriptions;  // at every connection, QoS 1
  };
  // Called on the network thread; none may wait for a message.
  struct Handlers {
    std::function<void()> connected;           // the SUBSCRIBE has gone out
    std::function<void(int rc)> disconnected;  // rc != 0: not our own disconnect
    std::function<void(const std::string& topic, const std::string& payload)> message;
  };

  // Makes the client. Throws UsageError for credentials that cannot be set, UnavailableError
  // when libmosquitto cannot be loaded.
  MqttConnection(Options options, Handlers handlers);
  // Disconnects, stops the network thread and frees the client.
  ~MqttConnection();
  // Starts connecting, on the network thread from now on (the handlers may run at once).
  // Throws UnavailableError when the connect cannot even start (a host that does not
  // resolve); a refused TCP connection is tried again.
  void start();
  MqttConnection(const MqttConnection&) = delete;
  MqttConnection& operator=(const MqttConnection&) = delete;

  // Until the broker acknowledged the subscriptions, or refused the connection, or the
  // deadline: 0 when subscribed, the CONNACK code when refused, -1 at the deadline.
  int wait_subscribed(std::chrono::steady_clock::time_point deadline);
  // The CONNACK code's text ("not authorised").
  std::string connack_text(int code) const;

  // Publishes; counts a QoS 1 message until the broker acknowledges it. A message while
  // the broker is away waits in the client (libmosquitto says MOSQ_ERR_NO_CONN: not a
  // failure). Throws UnavailableError naming the topic and the broker for any other error.
  void publish(const std::string& topic, const std::string& payload, bool retain, int qos = 1);
  // Waits at most `timeout` for every QoS 1 message sent to be acknowledged; how many are
  // not.
  std::size_t flush(std::chrono::milliseconds timeout);

  const BrokerUrl& url() const { return options_.url; }

 private:
  void on_connect(int rc);
  void on_disconnect(int rc);
  void on_subscribe(int mid);
  void on_publish(int mid);
  void on_message(const mosquitto_message& raw);

  Options options_;
  Handlers handlers_;
  const MosquittoApi* mq_ = nullptr;
  mosquitto* mosq_ = nullptr;
  bool started_ = false;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool subscribed_ = false;
  int subscribe_mid_ = -1;
  int refused_ = 0;  // the broker's CONNACK code when it refused the connection
  // QoS 1 publishes not yet acknowledged. The acknowledgement may come (on the network
  // thread) before mosquitto_publish returns its mid: then it waits in acked_early_.
  std::set<int> unacked_, acked_early_;
};

}  // namespace mars::net
