#include "net/join.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "net/liveness.h"

namespace mars::net {

using Clock = std::chrono::steady_clock;

namespace {

// An encrypted key would make OpenSSL ask on the terminal: no password, so it fails instead.
int no_key_password(char*, int, int, void*) { return 0; }

// What the probe sees, filled in by libmosquitto's callbacks (one thread: mosquitto_loop).
struct Probe {
  std::string presence_topic, alive_topic;
  int connack = -1;
  int subscribe_mid = -1;
  bool subscribed = false;
  std::optional<Presence> presence;
  std::string heard;  // the session of a heartbeat heard
};

// Connects `m` (blocking), trying again while the TCP connection is refused (a broker
// starting up) until the deadline; "" or why not.
std::string connect_until(const MosquittoApi& mq, mosquitto* m, const BrokerUrl& url, int keepalive,
                          Clock::time_point deadline) {
  for (;;) {
    const int rc = mq.mosquitto_connect(m, url.host.c_str(), url.port, keepalive);
    if (rc == MOSQ_ERR_SUCCESS) return {};
    // MOSQ_ERR_ERRNO: the TCP connect failed (refused: perhaps a broker starting up), tried
    // again until the deadline; anything else (a host that does not resolve) is final.
    const std::string failure =
        rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno)) : mq.mosquitto_strerror(rc);
    if (rc != MOSQ_ERR_ERRNO) return failure;
    if (Clock::now() >= deadline) return failure + ", until the connect timeout";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// Runs the client until done() or `until`; the error that ended it early, or success.
template <class Done>
int loop_until(const MosquittoApi& mq, mosquitto* m, Clock::time_point until, Done done) {
  while (!done() && Clock::now() < until)
    if (const int rc = mq.mosquitto_loop(m, 50, 1); rc != MOSQ_ERR_SUCCESS) return rc;
  return MOSQ_ERR_SUCCESS;
}

RefusedError tls_refused(const std::string& text) {
  return RefusedError(text +
                      " (the TLS handshake failed: check --broker-ca and the broker's certificate, "
                      "or --broker-cert and --broker-key when it asks for a client certificate)");
}

void close_client(const MosquittoApi& mq, mosquitto* m) {
  mq.mosquitto_disconnect(m);
  mq.mosquitto_loop(m, 0, 1);  // sends the DISCONNECT
  mq.mosquitto_destroy(m);
}

}  // namespace

std::string apply_credentials(const MosquittoApi& mq, mosquitto* m, const BrokerUrl& url,
                              const BrokerCredentials& c) {
  if (url.tls) {
    const char* ca = c.ca_file.empty() ? nullptr : c.ca_file.c_str();
    const int rc = mq.mosquitto_tls_set(
        m, ca, ca ? nullptr : "/etc/ssl/certs", c.cert_file.empty() ? nullptr : c.cert_file.c_str(),
        c.key_file.empty() ? nullptr : c.key_file.c_str(), no_key_password);
    if (rc != MOSQ_ERR_SUCCESS) return fmt::format("TLS: {}", mq.mosquitto_strerror(rc));
  }
  if (!c.username.empty()) {
    const int rc = mq.mosquitto_username_pw_set(m, c.username.c_str(),
                                                c.password.empty() ? nullptr : c.password.c_str());
    if (rc != MOSQ_ERR_SUCCESS) return fmt::format("user name: {}", mq.mosquitto_strerror(rc));
  }
  return {};
}

RefusedError refused_error(const BrokerUrl& url, const std::string& name, const std::string& why) {
  return RefusedError(
      fmt::format("the MQTT broker at {} refused {}: {} (its user name is its party name; see "
                  "--broker-password-file, --broker-cert and docs/messages.md, \"Who may talk\")",
                  url.text, name, why));
}

void check_name_and_clear(const MosquittoApi& mq, const JoinCheck& join) {
  Probe probe;
  probe.presence_topic = join.topics.presence(join.name);
  probe.alive_topic = join.topics.alive(join.name);
  const std::string id = client_id(join.topics.team(), join.name, join.life.session) + "-probe";
  mosquitto* m = mq.mosquitto_new(id.c_str(), true, &probe);
  if (!m) throw std::bad_alloc();
  if (const std::string why = apply_credentials(mq, m, join.url, join.credentials); !why.empty()) {
    mq.mosquitto_destroy(m);
    throw UsageError(fmt::format("the broker credentials for {}: {}", join.url.text, why));
  }
  mq.mosquitto_connect_callback_set(
      m, [](mosquitto*, void* data, int rc) { static_cast<Probe*>(data)->connack = rc; });
  mq.mosquitto_subscribe_callback_set(m, [](mosquitto*, void* data, int mid, int, const int*) {
    auto* p = static_cast<Probe*>(data);
    if (mid == p->subscribe_mid) p->subscribed = true;
  });
  mq.mosquitto_message_callback_set(m, [](mosquitto*, void* data, const mosquitto_message* msg) {
    auto* p = static_cast<Probe*>(data);
    const std::string payload(static_cast<const char*>(msg->payload),
                              static_cast<std::size_t>(msg->payloadlen));
    if (p->presence_topic == msg->topic) {
      p->presence = read_presence(payload);
    } else if (p->alive_topic == msg->topic) {
      const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
      if (j.is_object() && j.contains("session") && j["session"].is_string())
        p->heard = j["session"].get<std::string>();
    }
  });

  if (const std::string why = connect_until(mq, m, join.url, join.keepalive, join.deadline);
      !why.empty()) {
    mq.mosquitto_destroy(m);
    const std::string text =
        fmt::format("cannot reach the MQTT broker at {}: {}", join.url.text, why);
    if (why == mq.mosquitto_strerror(MOSQ_ERR_TLS)) throw tls_refused(text);
    throw UnavailableError(text);
  }
  const int rc = loop_until(mq, m, join.deadline, [&] { return probe.connack >= 0; });
  if (probe.connack != 0) {
    const int connack = probe.connack;
    close_client(mq, m);
    if (connack > 0) throw refused_error(join.url, join.name, mq.mosquitto_connack_string(connack));
    const std::string text =
        fmt::format("cannot reach the MQTT broker at {}: no answer to CONNECT", join.url.text);
    // A broker that wants a client certificate ends the handshake on the first read.
    if (join.url.tls && rc != MOSQ_ERR_SUCCESS) throw tls_refused(text);
    throw UnavailableError(text);
  }
  char* topics[] = {probe.presence_topic.data(), probe.alive_topic.data()};
  mq.mosquitto_subscribe_multiple(m, &probe.subscribe_mid, 2, topics, 0, 0, nullptr);
  loop_until(mq, m, join.deadline, [&] { return probe.subscribed; });
  // The retained presence comes right after the subscription's acknowledgement.
  loop_until(mq, m, std::min(join.deadline, Clock::now() + std::chrono::milliseconds(300)),
             [&] { return probe.presence.has_value(); });
  if (probe.presence && probe.presence->up && probe.presence->session != join.life.session) {
    // Up: alive, or a life that died while the broker could not tell (it was away).
    loop_until(mq, m, Clock::now() + Liveness::kSilence + Liveness::kHeartbeat,
               [&] { return probe.heard == probe.presence->session; });
    if (probe.heard == probe.presence->session) {
      const std::string other = probe.presence->session;
      close_client(mq, m);
      throw RefusedError(fmt::format(
          "the name '{}' is taken in team '{}' on {}: a party of that name is alive (session "
          "{}). Stop it first, or give this one another --name",
          join.name, join.topics.team(), join.url.text, other));
    }
  }
  close_client(mq, m);
  if (probe.presence && probe.presence->session != join.life.session)
    forget_session(mq, join.url, join.credentials,
                   client_id(join.topics.team(), join.name, probe.presence->session),
                   join.deadline);
}

void forget_session(const MosquittoApi& mq, const BrokerUrl& url,
                    const BrokerCredentials& credentials, const std::string& client,
                    Clock::time_point deadline) {
  mosquitto* m = mq.mosquitto_new(client.c_str(), true, nullptr);
  if (!m) return;
  int connack = -1;
  mq.mosquitto_user_data_set(m, &connack);
  mq.mosquitto_connect_callback_set(
      m, [](mosquitto*, void* data, int rc) { *static_cast<int*>(data) = rc; });
  if (apply_credentials(mq, m, url, credentials).empty() &&
      mq.mosquitto_connect(m, url.host.c_str(), url.port, 5) == MOSQ_ERR_SUCCESS) {
    loop_until(mq, m, deadline, [&] { return connack >= 0; });
    close_client(mq, m);
    return;
  }
  mq.mosquitto_destroy(m);
}

}  // namespace mars::net
