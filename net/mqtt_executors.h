// Executors outside mars reached over an MQTT broker (`mars run --executor-broker URL`):
// per agent, the executor protocol's objects (reactive/transport/executor_protocol.h) on
//   mars/<team>/executor/<agent>/in        mars -> executor, QoS 1
//   mars/<team>/executor/<agent>/out       executor -> mars, QoS 1
//   mars/<team>/executor/<agent>/presence  retained {"status": "up" | "down"}: the executor
//                                          says up once it has subscribed; its last will,
//                                          left with the broker, says down
// One client (one connection) serves every agent's link. An executor whose presence goes
// down after it was up is gone: the broker publishes the last will at once when its
// process dies.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "reactive/transport/executor_link.h"

namespace mars::net {

class MqttExecutors {
 public:
  // Connects to the broker at `url` (mqtt://HOST:PORT) for the team's topics. Throws
  // UsageError for a bad URL or team name, UnavailableError when no broker answers within
  // `connect_timeout` or libmosquitto cannot be loaded (exit 35).
  MqttExecutors(const std::string& url, const std::string& team,
                std::chrono::milliseconds connect_timeout);
  ~MqttExecutors();
  MqttExecutors(const MqttExecutors&) = delete;
  MqttExecutors& operator=(const MqttExecutors&) = delete;

  // The link to the executor of `agent`; it must not outlive this object.
  std::unique_ptr<reactive::ExecutorLink> link(const std::string& agent);

  class Client;  // the libmosquitto side (net/mqtt_executors.cpp)

 private:
  std::unique_ptr<Client> client_;
};

}  // namespace mars::net
