// Who may talk: a broker with TLS, no anonymous clients, passwords or client certificates,
// and the ACL of docs/messages.md ("Who may talk"), with certificates the test makes with
// openssl (tests/support/broker.h). A client without credentials cannot publish to a team, a
// party cannot publish under another's name, and what the ACL lets through but is not what
// it says (a forged `from`, a stranger of the team) is dropped by the receiving transport.
// Skips when mosquitto, openssl or mosquitto_passwd is missing.
#include <mosquitto.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "core/error.h"
#include "net/liveness.h"
#include "net/mosquitto_api.h"
#include "net/mqtt_transport.h"
#include "tests/net/stderr_capture.h"
#include "tests/support/broker.h"

namespace mars::net {
namespace {

using namespace std::chrono_literals;
using reactive::Message;
using reactive::MessageKind;
using test::BrokerSecurity;
using test::TestBroker;
using Clock = std::chrono::steady_clock;

#define SKIP_WITHOUT_SECURE_BROKER()                                               \
  if (!TestBroker::binary() || !TestBroker::can_secure()) {                        \
    WARN(                                                                          \
        "skipped: needs mosquitto, mosquitto_passwd and openssl (apt-get install " \
        "mosquitto openssl)");                                                     \
    return;                                                                        \
  }

const std::vector<std::string> kUsers = {"control", "rover-a", "rover-b", "lander-l", "eve"};
const std::vector<std::string> kTeam = {"control", "rover-a", "rover-b", "lander-l"};

MqttOptions secure_options(const TestBroker& broker, const std::string& me, bool password = true) {
  MqttOptions o;
  o.broker_url = broker.url();
  o.team = "t";
  o.me = me;
  o.parties = kTeam;
  o.connect_timeout = 5s;
  o.credentials.ca_file = broker.ca_file();
  if (password) {
    o.credentials.username = me;
    o.credentials.password = TestBroker::password_of(me);
  }
  return o;
}

Message message(MessageKind kind, const std::string& from, const std::string& to) {
  Message m;
  m.kind = kind;
  m.from = from;
  m.to = to;
  return m;
}

// A plain libmosquitto client over TLS, as another program would be: `user` and `password`
// ("" for none). connack() is the broker's answer (0: accepted).
class RawTlsClient {
 public:
  RawTlsClient(const TestBroker& broker, const std::string& user, const std::string& password) {
    m_ = mq_.mosquitto_new(nullptr, true, this);
    REQUIRE(m_);
    REQUIRE(mq_.mosquitto_tls_set(m_, broker.ca_file().c_str(), nullptr, nullptr, nullptr,
                                  nullptr) == MOSQ_ERR_SUCCESS);
    if (!user.empty())
      mq_.mosquitto_username_pw_set(m_, user.c_str(),
                                    password.empty() ? nullptr : password.c_str());
    mq_.mosquitto_connect_callback_set(m_, [](mosquitto*, void* self, int rc) {
      static_cast<RawTlsClient*>(self)->connack_ = rc;
    });
    mq_.mosquitto_publish_callback_set(
        m_, [](mosquitto*, void* self, int) { ++static_cast<RawTlsClient*>(self)->acked_; });
    REQUIRE(mq_.mosquitto_connect(m_, "127.0.0.1", broker.port(), 5) == MOSQ_ERR_SUCCESS);
    const auto deadline = Clock::now() + 5s;
    while (connack_ < 0 && Clock::now() < deadline)
      if (mq_.mosquitto_loop(m_, 50, 1) != MOSQ_ERR_SUCCESS) break;
  }
  ~RawTlsClient() {
    mq_.mosquitto_disconnect(m_);
    mq_.mosquitto_loop(m_, 0, 1);
    mq_.mosquitto_destroy(m_);
  }
  int connack() const { return connack_; }
  // QoS 1, and waits for the broker's acknowledgement: an ACL denial is acknowledged too
  // (MQTT 3.1.1 has no way to say no), the message just goes nowhere.
  void publish(const std::string& topic, const std::string& payload) {
    const int before = acked_;
    REQUIRE(mq_.mosquitto_publish(m_, nullptr, topic.c_str(), static_cast<int>(payload.size()),
                                  payload.data(), 1, false) == MOSQ_ERR_SUCCESS);
    const auto deadline = Clock::now() + 3s;
    while (acked_ == before && Clock::now() < deadline) mq_.mosquitto_loop(m_, 50, 1);
    REQUIRE(acked_ > before);
  }

 private:
  const MosquittoApi& mq_ = mosquitto_api();
  mosquitto* m_ = nullptr;
  int connack_ = -1;
  int acked_ = 0;
};

// A well-formed message on the wire: what a transport would send, with a session.
std::string wire(MessageKind kind, const std::string& from, const std::string& to, int n) {
  Message m = message(kind, from, to);
  m.id = from + "#" + std::to_string(n);
  nlohmann::json j = m.to_json();
  j["session"] = "0123456789abcdef";
  return j.dump();
}

TEST_CASE("a TLS broker with an ACL: without credentials nobody joins the team", "[net]") {
  SKIP_WITHOUT_SECURE_BROKER();
  TestBroker broker(BrokerSecurity{"t", kUsers, false});

  // A raw client: no user name, a wrong password.
  CHECK(RawTlsClient(broker, "", "").connack() == 5);  // not authorised
  CHECK(RawTlsClient(broker, "rover-a", "guess").connack() == 5);
  // The transport says so with exit 37, not 35: trying again will not help.
  for (const bool with_password : {false, true}) {
    MqttOptions o = secure_options(broker, "rover-a", with_password);
    if (with_password) o.credentials.password = "guess";
    try {
      MqttTransport t(o);
      FAIL("joined with " << (with_password ? "a wrong password" : "no password"));
    } catch (const RefusedError& e) {
      CHECK(e.code() == ExitCode::Refused);
      CHECK_THAT(e.what(), Catch::Contains("refused rover-a") && Catch::Contains(broker.url()));
    }
  }
  // Without the CA, the broker's certificate is not trusted: the handshake fails.
  MqttOptions o = secure_options(broker, "rover-a");
  o.credentials.ca_file.clear();
  CHECK_THROWS_AS(MqttTransport(o), RefusedError);
}

TEST_CASE(
    "a TLS broker with an ACL: a party cannot publish as another, forged and stranger's "
    "messages are dropped",
    "[net]") {
  SKIP_WITHOUT_SECURE_BROKER();
  TestBroker broker(BrokerSecurity{"t", kUsers, false});
  MqttTransport a(secure_options(broker, "rover-a"));
  MqttTransport lander(secure_options(broker, "lander-l"));
  REQUIRE(lander.wait_for_presence({"rover-a"}, 5s));

  // The team talks.
  a.send(message(MessageKind::HelpRequest, "rover-a", "lander-l"));
  auto got = lander.receive("lander-l", 3s);
  REQUIRE(got);
  CHECK(got->from == "rover-a");

  test::StderrCapture err;
  RawTlsClient b(broker, "rover-b", TestBroker::password_of("rover-b"));
  REQUIRE(b.connack() == 0);
  // rover-b on rover-a's topic: the ACL drops it at the broker.
  b.publish("mars/t/from/rover-a/to/lander-l",
            wire(MessageKind::NewPlan, "rover-a", "lander-l", 7));
  // rover-b on its own topic, saying it is Control: the broker lets it through, the
  // receiving transport drops it.
  b.publish("mars/t/from/rover-b/to/lander-l", wire(MessageKind::Stop, "control", "lander-l", 1));
  // eve is a user of the broker, not of the team.
  RawTlsClient eve(broker, "eve", TestBroker::password_of("eve"));
  REQUIRE(eve.connack() == 0);
  eve.publish("mars/t/from/eve/to/lander-l", wire(MessageKind::NewPlan, "eve", "lander-l", 1));
  // And the team still talks: only rover-a's second message arrives.
  a.send(message(MessageKind::Tick, "rover-a", "lander-l"));
  got = lander.receive("lander-l", 3s);
  REQUIRE(got);
  CHECK(got->kind == MessageKind::Tick);
  CHECK(got->id == "rover-a#2");
  CHECK_FALSE(lander.receive("lander-l", 500ms));
  const TransportCounts counts = lander.counts();
  CHECK(counts.forged == 1);
  CHECK(counts.outsiders == 1);
  const std::string said = err.text();
  INFO(said);
  CHECK_THAT(said, Catch::Contains("lander-l: ignored a forged message on "
                                   "mars/t/from/rover-b/to/lander-l: it says it is from "
                                   "'control', on the topic of 'rover-b'"));
  CHECK_THAT(said, Catch::Contains("lander-l: ignored a stranger's message on "
                                   "mars/t/from/eve/to/lander-l: 'eve' is not of team t"));
  CHECK_THAT(broker.log(), Catch::Contains("Denied PUBLISH") &&
                               Catch::Contains("mars/t/from/rover-a/to/lander-l"));
}

TEST_CASE("a TLS broker with client certificates: the certificate is the party", "[net]") {
  SKIP_WITHOUT_SECURE_BROKER();
  TestBroker broker(BrokerSecurity{"t", kUsers, true});
  MqttOptions a_options = secure_options(broker, "rover-a", false);
  a_options.credentials.cert_file = broker.cert_file("rover-a");
  a_options.credentials.key_file = broker.key_file("rover-a");
  MqttTransport a(a_options);
  MqttOptions b_options = secure_options(broker, "rover-b", false);
  b_options.credentials.cert_file = broker.cert_file("rover-b");
  b_options.credentials.key_file = broker.key_file("rover-b");
  MqttTransport b(b_options);
  REQUIRE(a.wait_for_presence({"rover-b"}, 5s));
  a.send(message(MessageKind::HelpRequest, "rover-a", "rover-b"));
  const auto got = b.receive("rover-b", 3s);
  REQUIRE(got);
  CHECK(got->from == "rover-a");

  // No certificate: the handshake is refused. rover-b's certificate for lander-l: it is
  // rover-b to the broker, whose ACL then keeps it off lander-l's topics.
  CHECK_THROWS_AS(MqttTransport(secure_options(broker, "lander-l", false)), RefusedError);
  MqttOptions stolen = secure_options(broker, "lander-l", false);
  stolen.credentials.cert_file = broker.cert_file("rover-b");
  stolen.credentials.key_file = broker.key_file("rover-b");
  MqttTransport impostor(stolen);  // the broker takes it as rover-b: its presence goes nowhere
  std::this_thread::sleep_for(Liveness::kHeartbeat + 500ms);
  CHECK_FALSE(a.present("lander-l"));
  CHECK_THAT(broker.log(),
             Catch::Contains("Denied PUBLISH") && Catch::Contains("mars/t/from/lander-l/presence"));
}

}  // namespace
}  // namespace mars::net
