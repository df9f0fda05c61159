// The MQTT transport against a real mosquitto broker of the test's own (one per test case,
// on a free loopback port). Skips when the broker binary is not installed.
#include "net/mqtt_transport.h"

#include <fcntl.h>
#include <mosquitto.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "net/broker_url.h"
#include "net/mosquitto_api.h"
#include "tests/net/stderr_capture.h"
#include "tests/support/broker.h"

namespace mars::net {
namespace {

using namespace std::chrono_literals;
using reactive::Message;
using reactive::MessageKind;
using test::TestBroker;
using Clock = std::chrono::steady_clock;

#define SKIP_WITHOUT_BROKER()                                                \
  if (!TestBroker::binary()) {                                               \
    WARN("skipped: no mosquitto broker binary (apt-get install mosquitto)"); \
    return;                                                                  \
  }

MqttOptions options_for(const TestBroker& broker, const std::string& me,
                        const std::string& team = "t") {
  MqttOptions o;
  o.broker_url = broker.url();
  o.team = team;
  o.me = me;
  o.connect_timeout = 3s;
  o.keepalive = 5s;
  return o;
}

Message message(MessageKind kind, const std::string& from, const std::string& to, int tick = 0,
                nlohmann::json body = nlohmann::json::object()) {
  Message m;
  m.kind = kind;
  m.from = from;
  m.to = to;
  m.tick = tick;
  m.body = std::move(body);
  return m;
}

// Polls `condition` every 10 ms for at most `timeout`.
template <class Condition>
bool eventually(Condition condition, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!condition()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// Publishes `payload` as it is (QoS 1) with a plain libmosquitto client, as a peer with a
// bug or another program would; returns when the broker has it.
void publish_raw(const TestBroker& broker, const std::string& topic, const std::string& payload) {
  const MosquittoApi& mq = mosquitto_api();
  mosquitto* m = mq.mosquitto_new(nullptr, true, nullptr);
  REQUIRE(m);
  std::atomic<bool> published = false;
  mq.mosquitto_user_data_set(m, &published);
  mq.mosquitto_publish_callback_set(
      m, [](mosquitto*, void* flag, int) { *static_cast<std::atomic<bool>*>(flag) = true; });
  REQUIRE(mq.mosquitto_connect(m, "127.0.0.1", broker.port(), 5) == MOSQ_ERR_SUCCESS);
  REQUIRE(mq.mosquitto_publish(m, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                               payload.data(), 1, false) == MOSQ_ERR_SUCCESS);
  const auto deadline = Clock::now() + 3s;
  while (!published && Clock::now() < deadline) mq.mosquitto_loop(m, 50, 1);
  mq.mosquitto_disconnect(m);
  mq.mosquitto_loop(m, 0, 1);
  mq.mosquitto_destroy(m);
  REQUIRE(published);
}

using test::StderrCapture;

TEST_CASE("broker URLs: mqtt://HOST[:PORT] and mqtts://HOST[:PORT]", "[net]") {
  BrokerUrl u = parse_broker_url("mqtt://localhost:1884");
  CHECK(u.host == "localhost");
  CHECK(u.port == 1884);
  u = parse_broker_url("mqtt://10.0.0.7");
  CHECK(u.host == "10.0.0.7");
  CHECK(u.port == 1883);
  CHECK(parse_broker_url("mqtt://broker.example.org:65535").port == 65535);
  CHECK_FALSE(u.tls);
  u = parse_broker_url("mqtts://broker.example.org");
  CHECK(u.tls);
  CHECK(u.port == 8883);
  CHECK(parse_broker_url("mqtts://h:18883").port == 18883);

  for (const char* bad :
       {"http://localhost:1883", "localhost:1883", "ws://h:8883", "mqtt://", "mqtts://",
        "mqtt://:1883", "mqtt://h:", "mqtt://h:0", "mqtt://h:65536", "mqtt://h:12a",
        "mqtt://h:1883/topic", "mqtt://u@h", "mqtt://[::1]:1883", "mqtt://h h"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_broker_url(bad), UsageError);
  }
  CHECK_THROWS_WITH(parse_broker_url("mqtt://h:99999"),
                    Catch::Contains("mqtt://h:99999") && Catch::Contains("1..65535"));
  CHECK_THROWS_WITH(parse_broker_url("http://h"), Catch::Contains("scheme"));
  // Credentials never go in the URL (a command line is readable by every user).
  CHECK_THROWS_WITH(
      parse_broker_url("mqtts://rover-a:secret@h"),
      Catch::Contains("no user name in the URL") && Catch::Contains("--broker-password-file"));
}

TEST_CASE("libmosquitto is loaded at run time; a missing one says what to install", "[net]") {
  if (!std::getenv("MARS_LIBMOSQUITTO")) CHECK(mosquitto_library_name() == "libmosquitto.so.1");
  const auto unavailable = [](const std::string& library) {
    try {
      load_mosquitto_api(library);
    } catch (const UnavailableError& e) {
      CHECK(e.code() == ExitCode::Unavailable);
      return std::string(e.what());
    }
    FAIL("loaded " << library);
    return std::string();
  };
  // No such file: dlerror() says so.
  std::string why = unavailable("libmosquitto-not-installed.so.1");
  CHECK_THAT(why, Catch::Contains("libmosquitto-not-installed.so.1") &&
                      Catch::Contains("cannot open shared object file") &&
                      Catch::Contains("apt-get install libmosquitto1"));
  // A library that is not libmosquitto: the first function it lacks is named.
  why = unavailable("libm.so.6");
  CHECK_THAT(why, Catch::Contains("libm.so.6") && Catch::Contains("mosquitto_lib_init") &&
                      Catch::Contains("apt-get install libmosquitto1"));
  // The real one resolves every function.
  const MosquittoApi api = load_mosquitto_api("libmosquitto.so.1");
  CHECK(api.mosquitto_connack_string != nullptr);
  CHECK(std::string(api.mosquitto_strerror(MOSQ_ERR_NO_CONN)) ==
        mosquitto_api().mosquitto_strerror(MOSQ_ERR_NO_CONN));
}

TEST_CASE("team and party names that cannot be a topic level are refused", "[net]") {
  MqttOptions o;
  o.broker_url = "mqtt://127.0.0.1:1";  // refused before any connection is tried
  o.me = "a";
  for (const char* team : {"a/b", "x#", "+", ""}) {
    INFO(team);
    o.team = team;
    CHECK_THROWS_AS(MqttTransport(o), UsageError);
  }
  o.team = "t";
  for (const char* me : {"r/1", "#", "all", ""}) {
    INFO(me);
    o.me = me;
    CHECK_THROWS_AS(MqttTransport(o), UsageError);
  }
}

TEST_CASE("no broker: the constructor gives up within the connect timeout", "[net]") {
  MqttOptions o;
  o.broker_url = "mqtt://127.0.0.1:" + std::to_string(TestBroker::free_port());
  o.team = "t";
  o.me = "a";
  o.connect_timeout = 500ms;
  const auto start = Clock::now();
  try {
    MqttTransport transport(o);
    FAIL("connected to nothing");
  } catch (const UnavailableError& e) {
    CHECK(std::string(e.what()).find(o.broker_url) != std::string::npos);
    CHECK(e.code() == ExitCode::Unavailable);
  }
  CHECK(Clock::now() - start < 2s);
}

TEST_CASE("messages to one party and to all arrive intact, in order, with ids", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport a(options_for(broker, "a"));
  MqttTransport b(options_for(broker, "b"));
  MqttTransport c(options_for(broker, "c"));
  REQUIRE(a.wait_for_presence({"a", "b", "c"}, 3s));

  const nlohmann::json body = {{"fluents", {"at r1 wp2", "have-rock r1"}}, {"cost", 3.5}};
  a.send(message(MessageKind::HelpRequest, "a", "b", 4, body));
  auto got = b.receive("b", 2s);
  REQUIRE(got);
  CHECK(got->kind == MessageKind::HelpRequest);
  CHECK(got->tick == 4);
  CHECK(got->from == "a");
  CHECK(got->to == "b");
  CHECK(got->body == body);
  CHECK(got->id == "a#1");

  a.send(message(MessageKind::Tick, "a", "all", 5));
  for (MqttTransport* t : {&b, &c}) {
    got = t->receive(t->me(), 2s);
    REQUIRE(got);
    CHECK(got->kind == MessageKind::Tick);
    CHECK(got->id == "a#2");
  }
  CHECK_FALSE(a.receive("a", 200ms));  // its own broadcast does not come back

  // Ids count per sender name (Control speaks for the world too); direct and broadcast
  // messages keep their order.
  MqttTransport control(options_for(broker, "control"));
  REQUIRE(b.wait_for_presence({"control"}, 3s));
  control.send(message(MessageKind::Event, "world", "b"));
  got = b.receive("b", 2s);  // (two senders' messages have no order between them)
  REQUIRE(got);
  CHECK(got->id == "world#1");
  for (int i = 0; i < 100; ++i)
    a.send(message(MessageKind::Sensed, "a", i % 3 == 0 ? "all" : "b", i));
  for (int i = 0; i < 100; ++i) {
    got = b.receive("b", 2s);
    REQUIRE(got);
    CHECK(got->tick == i);
    CHECK(got->id == "a#" + std::to_string(i + 3));
  }
  CHECK_THROWS_AS(b.receive("c", 10ms), InternalError);  // one transport per party
}

TEST_CASE("observe_all: the log sees every message of the team in order, its own too", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  std::mutex mutex;
  std::vector<std::string> logged;
  MqttOptions o = options_for(broker, "control");
  o.observe_all = true;
  o.log = [&](const Message& m) {
    std::lock_guard lock(mutex);
    logged.push_back(m.id + ">" + m.to);
  };
  MqttTransport control(o);
  MqttTransport r1(options_for(broker, "r1"));
  MqttTransport r2(options_for(broker, "r2"));
  REQUIRE(control.wait_for_presence({"r1", "r2"}, 3s));

  const auto next_kind = [](MqttTransport& t) {
    const auto m = t.receive(t.me(), 2s);
    return m ? message_kind_name(m->kind) : "nothing";
  };
  control.send(message(MessageKind::Tick, "control", "all", 1));
  REQUIRE(next_kind(r1) == std::string("tick"));
  REQUIRE(next_kind(r2) == std::string("tick"));
  r1.send(message(MessageKind::HelpRequest, "r1", "r2", 1));
  REQUIRE(next_kind(r2) == std::string("help-request"));
  r2.send(message(MessageKind::HelpAnswer, "r2", "r1", 1));
  REQUIRE(next_kind(r1) == std::string("help-answer"));
  r1.send(message(MessageKind::TickDone, "r1", "control", 1));

  auto done = control.receive("control", 2s);  // not its own Tick: that is only logged
  REQUIRE(done);
  CHECK(done->kind == MessageKind::TickDone);
  const std::vector<std::string> expected = {"control#1>all", "r1#1>r2", "r2#1>r1", "r1#2>control"};
  CHECK(eventually(
      [&] {
        std::lock_guard lock(mutex);
        return logged.size() >= expected.size();
      },
      2s));
  std::lock_guard lock(mutex);
  CHECK(logged == expected);
}

TEST_CASE("presence: up when connected, down after a clean leave or a killed process", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;

  // A party in another process that dies without a word (no threads here yet: fork is safe).
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(ready[0]);
    try {
      MqttTransport doomed(options_for(broker, "doomed"));
      const char byte = 'u';
      if (write(ready[1], &byte, 1) != 1) _exit(2);
      for (;;) pause();
    } catch (...) {
      _exit(1);
    }
  }
  close(ready[1]);
  pollfd wait_ready{ready[0], POLLIN, 0};
  char byte = 0;
  const bool child_up = poll(&wait_ready, 1, 5000) == 1 && read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  if (!child_up) kill(child, SIGKILL);
  REQUIRE(child_up);

  MqttTransport observer(options_for(broker, "observer"));
  {
    MqttTransport leaving(options_for(broker, "leaving"));
    CHECK(observer.wait_for_presence({"observer", "leaving", "doomed"}, 3s));
    CHECK(observer.present("leaving"));
    CHECK_FALSE(observer.present("nobody"));
  }
  CHECK(eventually([&] { return !observer.present("leaving"); }, 2s));

  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  // The broker sends the last will when it notices: at once for a socket the kernel closed
  // (a silent network would take 1.5 keepalives).
  CHECK(eventually([&] { return !observer.present("doomed"); }, 3s));
}

TEST_CASE("a broker restart loses nothing: what was sent meanwhile arrives", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport a(options_for(broker, "a"));
  MqttTransport b(options_for(broker, "b"));
  REQUIRE(a.wait_for_presence({"b"}, 3s));

  broker.stop();  // it saves the sessions: b's subscriptions, what is queued for b
  a.send(message(MessageKind::NewPlan, "a", "b", 7, {{"plan", {"navigate r1 wp1 wp2"}}}));
  a.send(message(MessageKind::Stop, "a", "all", 8));
  broker.restart();

  auto got = b.receive("b", 6s);
  REQUIRE(got);
  CHECK(got->kind == MessageKind::NewPlan);
  CHECK(got->body["plan"][0] == "navigate r1 wp1 wp2");
  got = b.receive("b", 2s);
  REQUIRE(got);
  CHECK(got->kind == MessageKind::Stop);
  CHECK(b.present("a"));
}

TEST_CASE("a broker that restarts without its memory: the parties subscribe and say up again",
          "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport a(options_for(broker, "a"));
  MqttTransport b(options_for(broker, "b"));
  REQUIRE(a.wait_for_presence({"b"}, 3s));

  broker.restart(/*forget=*/true);
  // What a sends before b is back would find no subscriber; once a newcomer sees both up
  // (retained presence the broker had forgotten), they are subscribed again.
  MqttTransport c(options_for(broker, "c"));
  CHECK(c.wait_for_presence({"a", "b"}, 6s));
  a.send(message(MessageKind::Tick, "a", "all", 9));
  for (MqttTransport* t : {&b, &c}) {
    const auto got = t->receive(t->me(), 3s);
    REQUIRE(got);
    CHECK(got->kind == MessageKind::Tick);
  }
  b.send(message(MessageKind::HelpAnswer, "b", "a", 9));
  const auto got = a.receive("a", 3s);
  REQUIRE(got);
  CHECK(got->kind == MessageKind::HelpAnswer);
}

TEST_CASE("malformed payloads and second copies are not delivered", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport a(options_for(broker, "a"));
  MqttTransport b(options_for(broker, "b"));
  REQUIRE(a.wait_for_presence({"b"}, 3s));

  StderrCapture err;
  publish_raw(broker, "mars/t/from/x/to/b", "not json {");
  publish_raw(
      broker, "mars/t/from/x/to/b",
      R"({"kind":"launch","tick":1,"from":"x","to":"b","id":"x#1","body":{},"session":"s"})");
  publish_raw(broker, "mars/t/from/x/to/b",
              R"({"kind":"tick","tick":1,"from":"x","to":"c","id":"x#2","body":{},"session":"s"})");
  publish_raw(broker, "mars/t/from/x/to/b",
              R"({"kind":"tick","tick":1,"from":"x","to":"b","id":"x-3","body":{},"session":"s"})");
  publish_raw(broker, "mars/t/from/x/to/b",
              R"({"kind":"tick","tick":1,"from":"x","to":"b","id":"x#4","body":{}})");
  const std::string copy =
      R"({"kind":"event","tick":2,"from":"world","to":"b","id":"world#9","body":{},"session":"s"})";
  publish_raw(broker, "mars/t/from/control/to/b", copy);
  publish_raw(broker, "mars/t/from/control/to/b", copy);
  a.send(message(MessageKind::Tick, "a", "b", 3));

  auto got = b.receive("b", 2s);
  REQUIRE(got);
  CHECK(got->id == "world#9");
  got = b.receive("b", 2s);
  REQUIRE(got);
  CHECK(got->id == "a#1");
  CHECK_FALSE(b.receive("b", 200ms));
  const std::string said = err.text();
  INFO(said);
  CHECK(said.find("mars: b: ignored a malformed message on mars/t/from/x/to/b: not JSON") !=
        std::string::npos);
  CHECK(said.find("unknown message kind 'launch'") != std::string::npos);
  CHECK(said.find("it is to 'c'") != std::string::npos);
  CHECK(said.find("its id 'x-3' is not x#<n>") != std::string::npos);
  CHECK(said.find("no session") != std::string::npos);
  CHECK(b.counts().duplicates == 1);
  CHECK(b.counts().malformed == 5);
  CHECK(said.find("world#9") != std::string::npos);
}

TEST_CASE("receive gives up after its timeout", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport a(options_for(broker, "a"));
  const auto start = Clock::now();
  CHECK_FALSE(a.receive("a", 300ms));
  const auto waited = Clock::now() - start;
  CHECK(waited >= 290ms);
  CHECK(waited < 1s);
}

TEST_CASE("leaving while the broker is away takes a bounded time", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  auto a = std::make_unique<MqttTransport>(options_for(broker, "a"));
  broker.stop();
  a->send(message(MessageKind::Tick, "a", "all", 1));  // will never be confirmed
  const auto start = Clock::now();
  a.reset();
  CHECK(Clock::now() - start < 4s);
}

TEST_CASE("a new life does not receive what was queued for the one before it", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  // b's earlier life dies without a word: the broker keeps its session (its subscriptions,
  // what is queued for it) under that life's client id.
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(ready[0]);
    try {
      MqttTransport doomed(options_for(broker, "b"));
      const char byte = 'u';
      if (write(ready[1], &byte, 1) != 1) _exit(2);
      for (;;) pause();
    } catch (...) {
      _exit(1);
    }
  }
  close(ready[1]);
  char byte = 0;
  const bool child_up = read(ready[0], &byte, 1) == 1;
  close(ready[0]);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  REQUIRE(child_up);
  // Queued for the b that died (publish_raw returns when the broker has it).
  nlohmann::json queued = message(MessageKind::Tick, "a", "b", 1).to_json();
  queued["id"] = "a#1";
  queued["session"] = "s";
  publish_raw(broker, "mars/t/from/a/to/b", queued.dump());
  MqttTransport b(options_for(broker, "b"));
  CHECK_FALSE(b.receive("b", 300ms));
}

}  // namespace
}  // namespace mars::net
