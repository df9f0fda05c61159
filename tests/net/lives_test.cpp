// A long day on one broker: a name is one party's (a second one is refused before it
// joins), a party that restarts is a new life whose #1 is not a copy, a presence left "up"
// by a life that died unseen does not keep the name, a party that goes silent is noticed
// within the heartbeat bound (long before the broker's keepalive), and one that was cut off
// gives the name up to the life that joined after it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "core/error.h"
#include "net/liveness.h"
#include "net/message_ids.h"
#include "net/mosquitto_api.h"
#include "net/mqtt_transport.h"
#include "net/presence.h"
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

MqttOptions options_for(const TestBroker& broker, const std::string& me) {
  MqttOptions o;
  o.broker_url = broker.url();
  o.team = "t";
  o.me = me;
  o.connect_timeout = 8s;
  return o;
}

Message message(MessageKind kind, const std::string& from, const std::string& to, int tick = 0) {
  Message m;
  m.kind = kind;
  m.from = from;
  m.to = to;
  m.tick = tick;
  return m;
}

template <class Condition>
bool eventually(Condition condition, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!condition()) {
    if (Clock::now() >= deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

// Publishes `payload` retained (QoS 1) with a plain libmosquitto client; returns when the
// broker has it.
void publish_retained(const TestBroker& broker, const std::string& topic,
                      const std::string& payload) {
  const MosquittoApi& mq = mosquitto_api();
  mosquitto* m = mq.mosquitto_new(nullptr, true, nullptr);
  REQUIRE(m);
  bool published = false;
  mq.mosquitto_user_data_set(m, &published);
  mq.mosquitto_publish_callback_set(
      m, [](mosquitto*, void* flag, int) { *static_cast<bool*>(flag) = true; });
  REQUIRE(mq.mosquitto_connect(m, "127.0.0.1", broker.port(), 5) == MOSQ_ERR_SUCCESS);
  REQUIRE(mq.mosquitto_publish(m, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                               payload.data(), 1, true) == MOSQ_ERR_SUCCESS);
  const auto deadline = Clock::now() + 3s;
  while (!published && Clock::now() < deadline) mq.mosquitto_loop(m, 50, 1);
  mq.mosquitto_disconnect(m);
  mq.mosquitto_loop(m, 0, 1);
  mq.mosquitto_destroy(m);
  REQUIRE(published);
}

// A party in a child process (forked before any thread of the test's own transports
// starts), ready when it has joined; stop() / cont() freeze it as a partition would (its
// socket stays open, nothing comes from it).
class PartyProcess {
 public:
  PartyProcess(const TestBroker& broker, const std::string& name) {
    int ready[2];
    REQUIRE(pipe(ready) == 0);
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      close(ready[0]);
      try {
        MqttTransport party(options_for(broker, name));
        const char byte = 'u';
        if (write(ready[1], &byte, 1) != 1) _exit(2);
        while (!party.displaced()) std::this_thread::sleep_for(20ms);
        _exit(37);
      } catch (const RefusedError&) {
        _exit(37);
      } catch (...) {
        _exit(1);
      }
    }
    close(ready[1]);
    char byte = 0;
    up_ = read(ready[0], &byte, 1) == 1;
    close(ready[0]);
  }
  ~PartyProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool up() const { return up_; }
  void freeze() { kill(pid_, SIGSTOP); }
  void thaw() { kill(pid_, SIGCONT); }
  // Its exit code within `timeout`, or -1.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool up_ = false;
  bool exited_ = false;
};

TEST_CASE("message ids: a window of copies per session, bounded, and gaps counted", "[net]") {
  CHECK(message_number("rover-a#12", "rover-a") == 12);
  CHECK_FALSE(message_number("rover-a#12", "rover-b"));
  CHECK_FALSE(message_number("rover-a#", "rover-a"));
  CHECK_FALSE(message_number("rover-a#0", "rover-a"));
  CHECK_FALSE(message_number("rover-a#1x", "rover-a"));
  CHECK_FALSE(message_number("rover-a12", "rover-a"));

  DuplicateFilter filter;
  long long gap = 0;
  using V = DuplicateFilter::Verdict;
  CHECK(filter.take("a", "s1", 1, &gap) == V::New);
  CHECK(filter.take("a", "s1", 1, &gap) == V::Copy);
  CHECK(filter.take("a", "s1", 4, &gap) == V::New);
  CHECK(gap == 2);  // 2 and 3 not seen
  CHECK(filter.take("a", "s1", 3, &gap) == V::New);
  CHECK(gap == -1);  // late, fills one
  CHECK(filter.take("a", "s1", 3, &gap) == V::Copy);
  // A new life counts from 1 again: not a copy. The old life's copies still are.
  CHECK(filter.take("a", "s2", 1, &gap) == V::New);
  CHECK(filter.take("a", "s1", 4, &gap) == V::Copy);
  // Far below the window: taken as a copy (a day's worth of ids is not remembered).
  CHECK(filter.take("a", "s2", 1 + DuplicateFilter::kWindow + 5, &gap) == V::New);
  CHECK(filter.take("a", "s2", 2, &gap) == V::Copy);
  CHECK(filter.take("a", "s2", 10, &gap) == V::New);  // within the window, unseen
  CHECK(filter.take("a", "s2", 10, &gap) == V::Copy);
}

TEST_CASE("a second party of a name that is alive is refused before it joins", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport first(options_for(broker, "rover-a"));
  MqttTransport observer(options_for(broker, "observer"));
  REQUIRE(observer.wait_for_presence({"rover-a"}, 3s));
  const std::string life = observer.life_of("rover-a");
  CHECK(life == first.session());
  try {
    MqttTransport second(options_for(broker, "rover-a"));
    FAIL("two parties named rover-a joined team t");
  } catch (const RefusedError& e) {
    CHECK(e.code() == ExitCode::Refused);
    CHECK_THAT(e.what(), Catch::Contains("the name 'rover-a' is taken in team 't'") &&
                             Catch::Contains(first.session()));
  }
  // The first one never noticed: its session, its messages.
  CHECK(observer.present("rover-a"));
  CHECK(observer.life_of("rover-a") == life);
  first.send(message(MessageKind::Tick, "rover-a", "observer"));
  const auto got = observer.receive("observer", 2s);
  REQUIRE(got);
  CHECK(got->id == "rover-a#1");
}

TEST_CASE("a restarted party is a new life: its #1 is new, and the name is free again", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  MqttTransport b(options_for(broker, "b"));
  std::string first_life;
  {
    MqttTransport a(options_for(broker, "a"));
    REQUIRE(b.wait_for_presence({"a"}, 3s));
    first_life = b.life_of("a");
    a.send(message(MessageKind::Tick, "a", "b", 1));
    a.send(message(MessageKind::Tick, "a", "b", 2));
    for (int tick : {1, 2}) {
      const auto got = b.receive("b", 2s);
      REQUIRE(got);
      CHECK(got->tick == tick);
    }
  }
  CHECK(eventually([&] { return !b.present("a"); }, 2s));
  MqttTransport a(options_for(broker, "a"));
  REQUIRE(b.wait_for_presence({"a"}, 3s));
  CHECK(b.life_of("a") == a.session());
  CHECK(b.life_of("a") != first_life);
  a.send(message(MessageKind::Tick, "a", "b", 3));
  const auto got = b.receive("b", 2s);
  REQUIRE(got);  // was dropped as a second copy of a#1 before sessions
  CHECK(got->id == "a#1");
  CHECK(got->tick == 3);
  CHECK(b.counts().duplicates == 0);
}

TEST_CASE("a presence left up by a life nobody hears does not keep the name", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  // What a life that died while the broker could not tell leaves behind: its presence up,
  // retained, and no heartbeat ever again.
  const Life dead{"00000000deadbeef", 1};
  publish_retained(broker, "mars/t/from/a/presence", presence_payload("a", true, dead));
  MqttTransport observer(options_for(broker, "observer"));
  std::this_thread::sleep_for(Liveness::kRejoinGrace + 500ms);  // it joined: all had a chance
  CHECK_FALSE(observer.present("a"));                           // up, but silent
  const auto start = Clock::now();
  MqttTransport a(options_for(broker, "a"));  // listens a heartbeat bound, then joins
  CHECK(Clock::now() - start >= Liveness::kSilence);
  CHECK(observer.wait_for_presence({"a"}, 3s));
  CHECK(observer.life_of("a") == a.session());
}

TEST_CASE("a party that goes silent is gone within the heartbeat bound, back when it speaks",
          "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  PartyProcess frozen(broker, "rover-b");
  REQUIRE(frozen.up());
  MqttTransport observer(options_for(broker, "observer"));
  REQUIRE(observer.wait_for_presence({"rover-b"}, 3s));
  const std::string life = observer.life_of("rover-b");
  std::this_thread::sleep_for(Liveness::kRejoinGrace);  // past the grace of its own joining

  frozen.freeze();  // its socket stays open: the broker's keepalive (7.5 s) has not run out
  const auto frozen_at = Clock::now();
  REQUIRE(eventually([&] { return !observer.present("rover-b"); }, 6s));
  const auto noticed = Clock::now() - frozen_at;
  INFO("noticed after " << std::chrono::duration_cast<std::chrono::milliseconds>(noticed).count()
                        << " ms");
  CHECK(noticed >= Liveness::kSilence - Liveness::kHeartbeat);
  CHECK(noticed <= Liveness::kSilence + 1s);  // the documented bound, and a margin
  frozen.thaw();
  CHECK(eventually([&] { return observer.present("rover-b"); }, 3s));
  CHECK(observer.life_of("rover-b") == life);  // the same life: it was only cut off
}

TEST_CASE("a party cut off while another took its name leaves when it is back", "[net]") {
  SKIP_WITHOUT_BROKER();
  TestBroker broker;
  PartyProcess old_life(broker, "rover-b");
  REQUIRE(old_life.up());
  MqttTransport observer(options_for(broker, "observer"));
  REQUIRE(observer.wait_for_presence({"rover-b"}, 3s));
  old_life.freeze();
  REQUIRE(eventually([&] { return !observer.present("rover-b"); }, 6s));
  test::StderrCapture err;
  MqttTransport new_life(options_for(broker, "rover-b"));  // the old one is not heard: joins
  REQUIRE(observer.wait_for_presence({"rover-b"}, 3s));
  CHECK(observer.life_of("rover-b") == new_life.session());
  old_life.thaw();
  CHECK(old_life.wait_exit(10s) == 37);  // it sees the later life's presence and leaves
  CHECK_FALSE(new_life.displaced());
  std::this_thread::sleep_for(Liveness::kHeartbeat);
  CHECK(observer.present("rover-b"));
  CHECK(observer.life_of("rover-b") == new_life.session());
  (void)err.text();
}

}  // namespace
}  // namespace mars::net

namespace mars::net {
namespace {

// The sequence of a broker restart as Control's Liveness sees it (mosquitto 2.0: on its way
// out the broker publishes every client's last will, retained; a persistent session whose
// connection it had closed first gets it queued, and after the restart gets it as a queued
// message, not flagged retained, before the party it is about has reconnected).
TEST_CASE("after a broker restart a queued last will does not make a party gone at once", "[net]") {
  using namespace std::chrono_literals;
  const Clock::time_point t0 = Clock::time_point{} + 1000s;
  Liveness control("control");
  for (const char* name : {"rover-b", "rover-c"}) {
    control.presence(name, true, std::string(name) + "-life", 1, t0);
    control.heartbeat(name, std::string(name) + "-life", t0 + 1s);
  }
  control.heartbeat("control", "control-life", t0 + 1s);
  control.disconnected(t0 + 1500ms);  // the broker stops
  control.reconnected(t0 + 2500ms);   // and is back; Control reconnects first
  for (const char* name : {"rover-b", "rover-c"})
    control.presence(name, false, std::string(name) + "-life", 1, t0 + 2600ms);  // the queued wills
  control.heartbeat("control", "control-life", t0 + 3s);
  // A second later Control asks who is there: rover-b has not reconnected yet (its
  // libmosquitto waits 1 or 2 s between tries) but is not gone.
  CHECK(control.present("rover-b", t0 + 3600ms));
  CHECK(control.present("rover-c", t0 + 3600ms));
  // rover-b reconnects (its "up" and its heartbeats); rover-c never does.
  control.presence("rover-b", true, "rover-b-life", 1, t0 + 4500ms);
  for (auto at = t0 + 5s; at <= t0 + 12s; at += 1s) {
    control.heartbeat("control", "control-life", at);
    control.heartbeat("rover-b", "rover-b-life", at);
  }
  CHECK(control.present("rover-b", t0 + 12s));
  // rover-c is gone once the grace of the reconnection is over and nobody heard it.
  CHECK(control.present("rover-c", t0 + 2500ms + Liveness::kRejoinGrace - 1ms));
  CHECK_FALSE(control.present("rover-c", t0 + 2500ms + Liveness::kRejoinGrace));
  // Outside the grace a "down" is believed at once (a clean leave, a party killed).
  control.presence("rover-b", false, "rover-b-life", 1, t0 + 12s);
  CHECK_FALSE(control.present("rover-b", t0 + 12s));
}

}  // namespace
}  // namespace mars::net
