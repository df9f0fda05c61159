// The one MQTT connection under the bus and the executors (net/mqtt_connection.h), against a
// broker of the test's own: it subscribes at connecting and a message comes back on its
// handler, what it publishes is acknowledged before flush() returns, a publish the client
// cannot take throws (the one way a failed publish is told, to the bus and the executors
// alike), and no broker is a wait that ends at its deadline.
#include "net/mqtt_connection.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "net/broker_url.h"
#include "tests/support/broker.h"

namespace mars::net {
namespace {

using namespace std::chrono_literals;
using test::TestBroker;
using Clock = std::chrono::steady_clock;

struct Heard {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::pair<std::string, std::string>> messages;
  int connects = 0;
};

MqttConnection::Options options_for(const std::string& url, const std::string& id) {
  MqttConnection::Options o;
  o.url = parse_broker_url(url);
  o.client_id = id;
  o.subscriptions = {"mars/t/test/#"};
  return o;
}

MqttConnection::Handlers handlers_for(Heard& heard) {
  return {[&heard] {
            std::lock_guard lock(heard.mutex);
            ++heard.connects;
          },
          {},
          [&heard](const std::string& topic, const std::string& payload) {
            std::lock_guard lock(heard.mutex);
            heard.messages.emplace_back(topic, payload);
            heard.changed.notify_all();
          }};
}

}  // namespace

TEST_CASE("mqtt connection: subscribes, hears what it publishes, flushes", "[net][mqtt]") {
  if (!TestBroker::binary()) {
    WARN("skipped: no mosquitto broker binary (apt-get install mosquitto)");
    return;
  }
  TestBroker broker;
  Heard heard;
  MqttConnection connection(options_for(broker.url(), "connection-test"), handlers_for(heard));
  connection.start();
  REQUIRE(connection.wait_subscribed(Clock::now() + 5s) == 0);
  connection.publish("mars/t/test/one", "{\"n\": 1}", false);
  CHECK(connection.flush(5s) == 0);  // acknowledged
  std::unique_lock lock(heard.mutex);
  REQUIRE(heard.changed.wait_for(lock, 5s, [&] { return !heard.messages.empty(); }));
  CHECK(heard.messages.front() ==
        std::pair<std::string, std::string>{"mars/t/test/one", "{\"n\": 1}"});
  CHECK(heard.connects == 1);
}

TEST_CASE("mqtt connection: a publish the client cannot take throws, naming topic and broker",
          "[net][mqtt]") {
  if (!TestBroker::binary()) {
    WARN("skipped: no mosquitto broker binary (apt-get install mosquitto)");
    return;
  }
  TestBroker broker;
  Heard heard;
  MqttConnection connection(options_for(broker.url(), "connection-test"), handlers_for(heard));
  connection.start();
  REQUIRE(connection.wait_subscribed(Clock::now() + 5s) == 0);
  // A wildcard is no topic to publish on: libmosquitto refuses it.
  try {
    connection.publish("mars/t/test/+", "x", false);
    FAIL("the publish was taken");
  } catch (const UnavailableError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot publish on mars/t/test/+ at " + broker.url()));
  }
  CHECK(connection.flush(1s) == 0);  // nothing left waiting for it
}

TEST_CASE("mqtt connection: no broker is a wait that ends at its deadline", "[net][mqtt]") {
  Heard heard;
  MqttConnection connection(
      options_for("mqtt://127.0.0.1:" + std::to_string(TestBroker::free_port()), "nobody"),
      handlers_for(heard));
  connection.start();
  const auto start = Clock::now();
  CHECK(connection.wait_subscribed(start + 500ms) == -1);
  CHECK(Clock::now() - start < 3s);
  // Still away: a QoS 1 message waits in the client, it is no failure.
  CHECK_NOTHROW(connection.publish("mars/t/test/later", "x", false));
}

}  // namespace mars::net
