#include "net/mqtt_transport.h"

#include <fmt/format.h>
#include <mosquitto.h>

#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_set>

#include "core/error.h"
#include "net/broker_url.h"
#include "net/mosquitto_api.h"
#include "net/topics.h"

namespace mars::net {

using reactive::Message;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kQos = 1;
// libmosquitto counts reconnect delays in whole seconds: 1 s, then 2 s between tries.
constexpr unsigned kReconnectDelay = 1, kReconnectDelayMax = 2;
// How long a clean leave waits for the broker to acknowledge what was sent.
constexpr std::chrono::milliseconds kFlushTimeout{2000};

std::string presence_payload(const std::string& name, bool up) {
  return nlohmann::json{{"name", name}, {"status", up ? "up" : "down"}}.dump();
}

bool says_up(const std::string& payload) {
  const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
  if (!j.is_object()) return false;  // also discarded (not JSON) and empty (cleared)
  const auto status = j.find("status");
  return status != j.end() && *status == "up";
}

// Connects once with a clean session and leaves: whatever the broker kept for this client
// id from an earlier run (messages queued for a party that is gone) must not reach this
// one. Also where a broker that is not there is noticed. Returns why it failed, or "".
std::string clear_old_session(const MosquittoApi& mq, const BrokerUrl& url,
                              const std::string& client_id, int keepalive,
                              Clock::time_point deadline) {
  mosquitto* m = mq.mosquitto_new(client_id.c_str(), true, nullptr);
  if (!m) return "out of memory";
  int connack = -1;
  mq.mosquitto_user_data_set(m, &connack);
  mq.mosquitto_connect_callback_set(
      m, [](mosquitto*, void* data, int rc) { *static_cast<int*>(data) = rc; });
  std::string failure;
  for (;;) {
    const int rc = mq.mosquitto_connect(m, url.host.c_str(), url.port, keepalive);
    if (rc == MOSQ_ERR_SUCCESS) break;
    // MOSQ_ERR_ERRNO: the TCP connect failed (refused: perhaps a broker starting up), tried
    // again until the deadline; anything else (a host that does not resolve) is final.
    failure = rc == MOSQ_ERR_ERRNO ? std::string(std::strerror(errno)) : mq.mosquitto_strerror(rc);
    if (rc != MOSQ_ERR_ERRNO || Clock::now() >= deadline) {
      mq.mosquitto_destroy(m);
      return rc == MOSQ_ERR_ERRNO ? failure + ", until the connect timeout" : failure;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  while (connack < 0 && Clock::now() < deadline)
    if (mq.mosquitto_loop(m, 50, 1) != MOSQ_ERR_SUCCESS) break;
  if (connack < 0)
    failure = "no answer to CONNECT";
  else if (connack > 0)
    failure = mq.mosquitto_connack_string(connack);
  mq.mosquitto_disconnect(m);
  mq.mosquitto_loop(m, 0, 1);  // sends the DISCONNECT
  mq.mosquitto_destroy(m);
  return failure;
}

}  // namespace

// Everything the network thread and the caller's thread share is under `mutex_`. The
// network thread runs the on_* callbacks; libmosquitto itself is thread-safe.
class MqttTransport::Client {
 public:
  explicit Client(MqttOptions options);
  ~Client();

  void send(Message message);
  std::optional<Message> receive(std::chrono::milliseconds timeout);
  bool present(const std::string& name) const;
  bool wait_for_presence(const std::vector<std::string>& names,
                         std::chrono::milliseconds timeout) const;
  const std::string& me() const { return options_.me; }

 private:
  // QoS 1; while the broker is away libmosquitto keeps it and sends it on reconnecting.
  void publish(const std::string& topic, const std::string& payload, bool retain);
  void leave();

  void on_connect(int rc);
  void on_disconnect(int rc);
  void on_subscribe(int mid);
  void on_publish(int mid);
  void on_message(const mosquitto_message& raw);
  void on_presence(const std::string& name, const std::string& payload);
  std::optional<Message> decode(const std::string& topic, const std::string& payload,
                                const std::string& addressee) const;

  MqttOptions options_;
  BrokerUrl url_;
  TeamTopics topics_;
  const MosquittoApi* mq_ = nullptr;  // libmosquitto (net/mosquitto_api.h)
  mosquitto* mosq_ = nullptr;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  bool connected_ = false;
  bool subscribed_ = false;  // the broker acknowledged the subscriptions
  int subscribe_mid_ = -1;
  int refused_ = 0;  // the broker's CONNACK code when it refused us
  std::deque<Message> inbox_;
  std::unordered_set<std::string> seen_ids_;
  std::map<std::string, bool> up_;
  std::map<std::string, long long> sent_by_;
  // QoS 1 publishes not yet acknowledged. The acknowledgement may come (on the network
  // thread) before mosquitto_publish returns its mid: then it waits in acked_early_.
  std::set<int> unacked_, acked_early_;
};

MqttTransport::Client::Client(MqttOptions options)
    : options_(std::move(options)),
      url_(parse_broker_url(options_.broker_url)),
      topics_(options_.team) {
  check_topic_level("party name", options_.me);
  if (options_.me == "all") throw UsageError("a party cannot be named 'all' (it means everyone)");
  if (options_.keepalive < std::chrono::seconds(5))
    throw UsageError(
        fmt::format("an MQTT keepalive of {} s is too short (libmosquitto: 5 s or more)",
                    options_.keepalive.count()));
  mq_ = &mosquitto_api();  // after the checks: a usage error is told first
  const std::string client_id = "mars-" + options_.team + "-" + options_.me;
  const int keepalive = static_cast<int>(options_.keepalive.count());
  const auto deadline = Clock::now() + options_.connect_timeout;
  if (const std::string why = clear_old_session(*mq_, url_, client_id, keepalive, deadline);
      !why.empty())
    throw UnavailableError(fmt::format("cannot reach the MQTT broker at {}: {} ({} ms)", url_.text,
                                       why, options_.connect_timeout.count()));

  mosq_ = mq_->mosquitto_new(client_id.c_str(), /*clean_session=*/false, this);
  if (!mosq_) throw std::bad_alloc();
  mq_->mosquitto_connect_callback_set(
      mosq_, [](mosquitto*, void* self, int rc) { static_cast<Client*>(self)->on_connect(rc); });
  mq_->mosquitto_disconnect_callback_set(
      mosq_, [](mosquitto*, void* self, int rc) { static_cast<Client*>(self)->on_disconnect(rc); });
  mq_->mosquitto_subscribe_callback_set(mosq_,
                                        [](mosquitto*, void* self, int mid, int, const int*) {
                                          static_cast<Client*>(self)->on_subscribe(mid);
                                        });
  mq_->mosquitto_publish_callback_set(
      mosq_, [](mosquitto*, void* self, int mid) { static_cast<Client*>(self)->on_publish(mid); });
  mq_->mosquitto_message_callback_set(mosq_,
                                      [](mosquitto*, void* self, const mosquitto_message* m) {
                                        static_cast<Client*>(self)->on_message(*m);
                                      });
  const std::string down = presence_payload(options_.me, false);
  mq_->mosquitto_will_set(mosq_, topics_.presence(options_.me).c_str(),
                          static_cast<int>(down.size()), down.data(), kQos, true);
  mq_->mosquitto_reconnect_delay_set(mosq_, kReconnectDelay, kReconnectDelayMax, false);
  // Small messages at once: with Nagle's algorithm and the peer's delayed ACKs each one
  // waited about 40 ms (bench/fleet.py measured 44 ms per message before this).
  mq_->mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);

  // A refused TCP connect is retried by the network thread; anything else is final.
  const int rc = mq_->mosquitto_connect_async(mosq_, url_.host.c_str(), url_.port, keepalive);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO) {
    mq_->mosquitto_destroy(mosq_);
    throw UnavailableError(fmt::format("cannot connect to the MQTT broker at {}: {}", url_.text,
                                       mq_->mosquitto_strerror(rc)));
  }
  mq_->mosquitto_loop_start(mosq_);
  std::unique_lock lock(mutex_);
  const bool ready = changed_.wait_until(lock, deadline, [&] { return subscribed_ || refused_; });
  const int refused = refused_;
  lock.unlock();
  if (!ready || refused) {
    mq_->mosquitto_disconnect(mosq_);
    mq_->mosquitto_loop_stop(mosq_, false);
    mq_->mosquitto_destroy(mosq_);
    throw UnavailableError(refused
                               ? fmt::format("the MQTT broker at {} refused {}: {}", url_.text,
                                             options_.me, mq_->mosquitto_connack_string(refused))
                               : fmt::format("no MQTT broker at {} answered within {} ms",
                                             url_.text, options_.connect_timeout.count()));
  }
}

MqttTransport::Client::~Client() {
  leave();
  mq_->mosquitto_disconnect(mosq_);
  mq_->mosquitto_loop_stop(mosq_, false);
  mq_->mosquitto_destroy(mosq_);
}

void MqttTransport::Client::leave() {
  try {
    publish(topics_.presence(options_.me), presence_payload(options_.me, false), true);
  } catch (const Error& e) {
    std::fprintf(stderr, "mars: %s: %s\n", options_.me.c_str(), e.what());
  }
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, kFlushTimeout, [&] { return unacked_.empty(); });
  if (!unacked_.empty())
    std::fprintf(stderr, "mars: %s: left with %zu message(s) the broker at %s did not confirm\n",
                 options_.me.c_str(), unacked_.size(), url_.text.c_str());
}

void MqttTransport::Client::publish(const std::string& topic, const std::string& payload,
                                    bool retain) {
  int mid = 0;
  const int rc = mq_->mosquitto_publish(
      mosq_, &mid, topic.c_str(), static_cast<int>(payload.size()), payload.data(), kQos, retain);
  // While the connection is down, libmosquitto 2.0 keeps a QoS 1 message in its queue (and
  // sends it once connected again) but says MOSQ_ERR_NO_CONN: that is not a failure here.
  // tests/net checks that such a message arrives.
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_NO_CONN)
    throw UnavailableError(fmt::format("cannot publish on {} at {}: {}", topic, url_.text,
                                       mq_->mosquitto_strerror(rc)));
  std::lock_guard lock(mutex_);
  if (!acked_early_.erase(mid)) unacked_.insert(mid);
}

void MqttTransport::Client::send(Message message) {
  check_topic_level("addressee's name", message.to);
  {
    std::lock_guard lock(mutex_);
    message.id = message.from + "#" + std::to_string(++sent_by_[message.from]);
  }
  publish(topics_.to(message.to), message.to_json().dump(), false);
}

std::optional<Message> MqttTransport::Client::receive(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_for(lock, timeout, [&] { return !inbox_.empty(); })) return std::nullopt;
  Message m = std::move(inbox_.front());
  inbox_.pop_front();
  return m;
}

bool MqttTransport::Client::present(const std::string& name) const {
  std::lock_guard lock(mutex_);
  const auto it = up_.find(name);
  return it != up_.end() && it->second;
}

bool MqttTransport::Client::wait_for_presence(const std::vector<std::string>& names,
                                              std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    for (const std::string& name : names)
      if (const auto it = up_.find(name); it == up_.end() || !it->second) return false;
    return true;
  });
}

// --- the network thread ---

void MqttTransport::Client::on_connect(int rc) {
  if (rc != 0) {
    std::lock_guard lock(mutex_);
    refused_ = rc;
    changed_.notify_all();
    return;
  }
  // After a broker restart the session may be lost (no persistence): subscribe again.
  std::vector<std::string> topics;
  if (options_.observe_all) {
    topics = {topics_.everything()};
  } else {
    topics = {topics_.to(options_.me), topics_.to("all"), topics_.all_presence()};
  }
  std::vector<char*> subs;
  for (std::string& t : topics) subs.push_back(t.data());
  int mid = 0;
  mq_->mosquitto_subscribe_multiple(mosq_, &mid, static_cast<int>(subs.size()), subs.data(), kQos,
                                    0, nullptr);
  {
    std::lock_guard lock(mutex_);
    subscribe_mid_ = mid;
    connected_ = true;
  }
  // After the SUBSCRIBE: whoever sees this party up can count on its subscriptions.
  try {
    publish(topics_.presence(options_.me), presence_payload(options_.me, true), true);
  } catch (const Error& e) {
    std::fprintf(stderr, "mars: %s: %s\n", options_.me.c_str(), e.what());
  }
}

void MqttTransport::Client::on_disconnect(int rc) {
  std::lock_guard lock(mutex_);
  connected_ = false;
  subscribed_ = false;
  if (rc != 0)  // not our own disconnect: the network thread reconnects
    std::fprintf(stderr, "mars: %s: lost the MQTT broker at %s; reconnecting\n",
                 options_.me.c_str(), url_.text.c_str());
  changed_.notify_all();
}

void MqttTransport::Client::on_subscribe(int mid) {
  std::lock_guard lock(mutex_);
  if (mid == subscribe_mid_) subscribed_ = true;
  changed_.notify_all();
}

void MqttTransport::Client::on_publish(int mid) {
  std::lock_guard lock(mutex_);
  if (!unacked_.erase(mid)) acked_early_.insert(mid);
  changed_.notify_all();
}

void MqttTransport::Client::on_presence(const std::string& name, const std::string& payload) {
  const bool up = says_up(payload);
  std::lock_guard lock(mutex_);
  up_[name] = up;
  changed_.notify_all();
}

std::optional<Message> MqttTransport::Client::decode(const std::string& topic,
                                                     const std::string& payload,
                                                     const std::string& addressee) const {
  std::string reason;
  try {
    Message m = Message::from_json(nlohmann::json::parse(payload), topic);
    if (m.to == addressee) return m;
    reason = "it is to '" + m.to + "', on the topic of '" + addressee + "'";
  } catch (const nlohmann::json::parse_error& e) {
    reason = std::string("not JSON: ") + e.what();
  } catch (const InputError& e) {
    reason = e.message();
  } catch (const std::exception& e) {
    reason = e.what();
  }
  std::fprintf(stderr, "mars: %s: ignored a malformed message on %s: %s\n", options_.me.c_str(),
               topic.c_str(), reason.c_str());
  return std::nullopt;
}

void MqttTransport::Client::on_message(const mosquitto_message& raw) {
  const std::string topic = raw.topic;
  const std::string payload(static_cast<const char*>(raw.payload),
                            static_cast<std::size_t>(raw.payloadlen));
  const TeamTopics::Parsed about = topics_.parse(topic);
  if (about.kind == TeamTopics::Kind::Presence) return on_presence(about.name, payload);
  if (about.kind != TeamTopics::Kind::To) return;  // not ours to read

  std::optional<Message> m = decode(topic, payload, about.name);
  if (!m) return;
  const bool own_broadcast = about.name == "all" && m->from == options_.me;
  const bool for_me = about.name == options_.me || (about.name == "all" && !own_broadcast);
  {
    std::lock_guard lock(mutex_);
    if (!m->id.empty() && !seen_ids_.insert(m->id).second) {
      std::fprintf(stderr, "mars: %s: dropped a second copy of %s on %s\n", options_.me.c_str(),
                   m->id.c_str(), topic.c_str());
      return;
    }
  }
  if (options_.log && (options_.observe_all || !own_broadcast)) {
    try {
      options_.log(*m);
    } catch (const std::exception& e) {  // must not unwind into libmosquitto
      std::fprintf(stderr, "mars: %s: the message log failed: %s\n", options_.me.c_str(), e.what());
    }
  }
  if (!for_me) return;
  std::lock_guard lock(mutex_);
  inbox_.push_back(std::move(*m));
  changed_.notify_all();
}

// --- the Transport ---

MqttTransport::MqttTransport(MqttOptions options)
    : client_(std::make_unique<Client>(std::move(options))) {}

MqttTransport::~MqttTransport() = default;

void MqttTransport::send(Message message) { client_->send(std::move(message)); }

std::optional<Message> MqttTransport::receive(const std::string& me,
                                              std::chrono::milliseconds timeout) {
  if (me != client_->me())
    throw InternalError("the MQTT transport of '" + client_->me() + "' asked for '" + me +
                        "'s messages");
  return client_->receive(timeout);
}

bool MqttTransport::present(const std::string& name) const { return client_->present(name); }

bool MqttTransport::wait_for_presence(const std::vector<std::string>& names,
                                      std::chrono::milliseconds timeout) const {
  return client_->wait_for_presence(names, timeout);
}

const std::string& MqttTransport::me() const { return client_->me(); }

}  // namespace mars::net
