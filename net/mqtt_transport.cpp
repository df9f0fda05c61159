#include "net/mqtt_transport.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include "core/error.h"
#include "net/broker_url.h"
#include "net/join.h"
#include "net/liveness.h"
#include "net/message_ids.h"
#include "net/mqtt_connection.h"
#include "net/topics.h"

namespace mars::net {

using reactive::Message;
using Clock = std::chrono::steady_clock;

namespace {

// libmosquitto counts reconnect delays in whole seconds: 1 s, then 2 s between tries.
constexpr unsigned kReconnectDelay = 1, kReconnectDelayMax = 2;
// How long a clean leave waits for the broker to acknowledge what was sent.
constexpr std::chrono::milliseconds kFlushTimeout{2000};

bool is_team_party(const std::vector<std::string>& parties, const std::string& name) {
  return parties.empty() || std::find(parties.begin(), parties.end(), name) != parties.end();
}

}  // namespace

// Everything the network thread and the caller's thread share is under `mutex_`. The
// network thread (the connection's) runs the on_* callbacks, the heartbeat thread says
// "alive" every second; libmosquitto itself is thread-safe.
class MqttTransport::Client {
 public:
  explicit Client(MqttOptions options);
  ~Client();

  void send(Message message);
  std::optional<Message> receive(std::chrono::milliseconds timeout);
  bool present(const std::string& name) const;
  std::string life_of(const std::string& name) const;
  bool wait_for_presence(const std::vector<std::string>& names,
                         std::chrono::milliseconds timeout) const;
  bool displaced() const;
  const std::string& me() const { return options_.me; }
  const std::string& session() const { return life_.session; }
  TransportCounts counts() const;

 private:
  void publish_presence(bool up);
  void leave();
  void heartbeats();

  void on_connect();
  void on_disconnect(int rc);
  void on_message(const std::string& topic, const std::string& payload);
  void on_presence(const std::string& sender, const std::string& payload);
  void on_alive(const std::string& sender, const std::string& payload);
  // The message, or nullopt (said on stderr, counted) when it is not one to take.
  std::optional<Message> decode(const std::string& topic, const TeamTopics::Parsed& about,
                                const std::string& payload);

  MqttOptions options_;
  BrokerUrl url_;
  TeamTopics topics_;
  Life life_;
  std::unique_ptr<MqttConnection> connection_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  bool connected_ = false;
  bool ever_connected_ = false;
  bool displaced_ = false;
  bool leaving_ = false;
  bool cut_off_said_ = false;
  std::deque<Message> inbox_;
  DuplicateFilter duplicates_;
  Liveness liveness_;
  std::map<std::string, long long> sent_by_;
  TransportCounts counts_;
  std::thread heartbeat_thread_;
};

MqttTransport::Client::Client(MqttOptions options)
    : options_(std::move(options)),
      url_(parse_broker_url(options_.broker_url)),
      topics_(options_.team),
      life_(new_life()),
      liveness_(options_.me) {
  check_topic_level("party name", options_.me);
  if (options_.me == "all") throw UsageError("a party cannot be named 'all' (it means everyone)");
  if (options_.keepalive < std::chrono::seconds(5))
    throw UsageError(
        fmt::format("an MQTT keepalive of {} s is too short (libmosquitto: 5 s or more)",
                    options_.keepalive.count()));
  const MosquittoApi& mq = mosquitto_api();  // after the checks: a usage error is told first
  const int keepalive = static_cast<int>(options_.keepalive.count());
  const auto deadline = Clock::now() + options_.connect_timeout;
  // Before joining: nobody else alive under this name, and the broker forgets what it
  // kept for this name's earlier life (net/join.h).
  check_name_and_clear(
      mq, {url_, topics_, options_.me, options_.credentials, life_, keepalive, deadline});

  MqttConnection::Options connection;
  connection.url = url_;
  connection.client_id = client_id(options_.team, options_.me, life_.session);
  connection.clean_session = false;
  connection.credentials = options_.credentials;
  connection.will = MqttConnection::Will{topics_.presence(options_.me),
                                         presence_payload(options_.me, false, life_)};
  connection.keepalive_s = keepalive;
  connection.reconnect_delay = std::pair{kReconnectDelay, kReconnectDelayMax};
  if (options_.observe_all)
    connection.subscriptions = {topics_.everything()};
  else
    connection.subscriptions = {topics_.to_anyone_from_all(options_.me),
                                topics_.to_anyone_from_all("all"), topics_.all_presence(),
                                topics_.all_alive()};
  connection_ = std::make_unique<MqttConnection>(
      std::move(connection),
      MqttConnection::Handlers{[this] { on_connect(); }, [this](int rc) { on_disconnect(rc); },
                               [this](const std::string& topic, const std::string& payload) {
                                 on_message(topic, payload);
                               }});
  connection_->start();
  const int refused = connection_->wait_subscribed(deadline);
  if (refused != 0) {
    const std::string why = refused > 0 ? connection_->connack_text(refused) : std::string();
    connection_.reset();
    if (refused > 0) throw refused_error(url_, options_.me, why);
    throw UnavailableError(fmt::format("no MQTT broker at {} answered within {} ms", url_.text,
                                       options_.connect_timeout.count()));
  }
  heartbeat_thread_ = std::thread([this] { heartbeats(); });
}

MqttTransport::Client::~Client() {
  leave();
  connection_.reset();
  // A clean session under this life's client id: the broker drops what it kept for it.
  forget_session(mosquitto_api(), url_, options_.credentials,
                 client_id(options_.team, options_.me, life_.session),
                 Clock::now() + kFlushTimeout);
}

void MqttTransport::Client::leave() {
  {
    std::lock_guard lock(mutex_);
    leaving_ = true;
    changed_.notify_all();
  }
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
  // A displaced party says nothing: the presence under its name is the other one's now.
  if (!displaced()) {
    try {
      publish_presence(false);
    } catch (const Error& e) {
      std::fprintf(stderr, "mars: %s: %s\n", options_.me.c_str(), e.what());
    }
  }
  if (const std::size_t left = connection_->flush(kFlushTimeout))
    std::fprintf(stderr, "mars: %s: left with %zu message(s) the broker at %s did not confirm\n",
                 options_.me.c_str(), left, url_.text.c_str());
}

void MqttTransport::Client::publish_presence(bool up) {
  connection_->publish(topics_.presence(options_.me), presence_payload(options_.me, up, life_),
                       true);
}

void MqttTransport::Client::send(Message message) {
  check_topic_level("addressee's name", message.to);
  {
    std::lock_guard lock(mutex_);
    message.id = message.from + "#" + std::to_string(++sent_by_[message.from]);
    ++counts_.sent;
  }
  nlohmann::json wire = message.to_json();
  wire["session"] = life_.session;
  connection_->publish(topics_.to(options_.me, message.to), wire.dump(), false);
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
  return liveness_.present(name, Clock::now());
}

std::string MqttTransport::Client::life_of(const std::string& name) const {
  std::lock_guard lock(mutex_);
  return liveness_.session_of(name);
}

bool MqttTransport::Client::wait_for_presence(const std::vector<std::string>& names,
                                              std::chrono::milliseconds timeout) const {
  const auto deadline = Clock::now() + timeout;
  std::unique_lock lock(mutex_);
  for (;;) {
    const bool all = std::all_of(names.begin(), names.end(), [&](const std::string& n) {
      return liveness_.present(n, Clock::now());
    });
    if (all) return true;
    // Woken by each presence; heartbeats do not notify, so look again now and then.
    if (changed_.wait_until(lock, std::min(deadline, Clock::now() + Liveness::kHeartbeat)) ==
            std::cv_status::timeout &&
        Clock::now() >= deadline)
      return false;
  }
}

bool MqttTransport::Client::displaced() const {
  std::lock_guard lock(mutex_);
  return displaced_;
}

TransportCounts MqttTransport::Client::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

// --- the heartbeat thread ---

void MqttTransport::Client::heartbeats() {
  const std::string payload = nlohmann::json{{"session", life_.session}}.dump();
  std::unique_lock lock(mutex_);
  while (!leaving_) {
    if (connected_) {
      lock.unlock();
      try {
        connection_->publish(topics_.alive(options_.me), payload, false, 0);
      } catch (const Error&) {
        // the connection went away meanwhile: the network thread reconnects
      }
      lock.lock();
    }
    // Cut off: its own heartbeats do not come back. Said once, and again when it is over.
    const bool up = liveness_.link_up(Clock::now());
    if (ever_connected_ && !up && !cut_off_said_)
      std::fprintf(stderr, "mars: %s: no word from the broker at %s for %lld ms (cut off?)\n",
                   options_.me.c_str(), url_.text.c_str(),
                   static_cast<long long>(Liveness::kSilence.count()));
    else if (up && cut_off_said_)
      std::fprintf(stderr, "mars: %s: in touch with the broker at %s again\n", options_.me.c_str(),
                   url_.text.c_str());
    if (ever_connected_) cut_off_said_ = !up;
    changed_.wait_for(lock, Liveness::kHeartbeat, [&] { return leaving_; });
  }
}

// --- the network thread ---

void MqttTransport::Client::on_connect() {
  {
    std::lock_guard lock(mutex_);
    if (ever_connected_) ++counts_.reconnects;
    connected_ = ever_connected_ = true;
    liveness_.reconnected(Clock::now());
  }
  // After the SUBSCRIBE: whoever sees this party up can count on its subscriptions.
  try {
    if (!displaced()) publish_presence(true);
  } catch (const Error& e) {
    std::fprintf(stderr, "mars: %s: %s\n", options_.me.c_str(), e.what());
  }
}

void MqttTransport::Client::on_disconnect(int rc) {
  std::lock_guard lock(mutex_);
  connected_ = false;
  liveness_.disconnected(Clock::now());
  if (rc != 0)  // not our own disconnect: the network thread reconnects
    std::fprintf(stderr, "mars: %s: lost the MQTT broker at %s; reconnecting\n",
                 options_.me.c_str(), url_.text.c_str());
  changed_.notify_all();
}

void MqttTransport::Client::on_presence(const std::string& sender, const std::string& payload) {
  const std::optional<Presence> p = read_presence(payload);
  if (!p || p->name != sender || !is_team_party(options_.parties, sender)) return;
  bool reassert = false;
  {
    std::lock_guard lock(mutex_);
    if (sender == options_.me && p->session != life_.session) {
      // Another life under this name. The name is the one's that joined last: this one
      // leaves when the other joined after it; else it says again that it is up (the
      // other's presence, or its last will, took the retained place).
      if (p->up && p->since_us > life_.since_us) {
        if (!displaced_)
          std::fprintf(stderr,
                       "mars: %s: another party named %s joined team %s (session %s) after "
                       "this one (session %s): the name is its now; leaving\n",
                       options_.me.c_str(), options_.me.c_str(), options_.team.c_str(),
                       p->session.c_str(), life_.session.c_str());
        displaced_ = true;
      } else {
        reassert = !displaced_ && connected_;
      }
    } else {
      liveness_.presence(sender, p->up, p->session, p->since_us, Clock::now());
    }
    changed_.notify_all();
  }
  if (reassert) {
    try {
      publish_presence(true);
    } catch (const Error&) {
    }
  }
}

void MqttTransport::Client::on_alive(const std::string& sender, const std::string& payload) {
  const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
  if (!j.is_object() || !j.contains("session") || !j["session"].is_string()) return;
  std::lock_guard lock(mutex_);
  liveness_.heartbeat(sender, j["session"].get<std::string>(), Clock::now());
}

std::optional<Message> MqttTransport::Client::decode(const std::string& topic,
                                                     const TeamTopics::Parsed& about,
                                                     const std::string& payload) {
  std::string reason;
  long long TransportCounts::*count = &TransportCounts::malformed;
  try {
    nlohmann::json wire = nlohmann::json::parse(payload);
    std::string session;
    if (wire.is_object()) {
      if (const auto s = wire.find("session"); s != wire.end() && s->is_string())
        session = s->get<std::string>();
      wire.erase("session");
    }
    Message m = Message::from_json(wire, topic);
    if (!is_team_party(options_.parties, about.sender)) {
      reason = fmt::format("'{}' is not of team {}", about.sender, options_.team);
      count = &TransportCounts::outsiders;
    } else if (m.from != about.sender && !(about.sender == "control" && m.from == "world")) {
      reason = fmt::format("it says it is from '{}', on the topic of '{}'", m.from, about.sender);
      count = &TransportCounts::forged;
    } else if (m.to != about.addressee) {
      reason = fmt::format("it is to '{}', on the topic of '{}'", m.to, about.addressee);
    } else if (session.empty()) {
      reason = "no session";
    } else if (const auto n = message_number(m.id, m.from); !n) {
      reason = fmt::format("its id '{}' is not {}#<n>", m.id, m.from);
    } else {
      long long gap = 0;
      std::lock_guard lock(mutex_);
      if (duplicates_.take(m.from, session, *n, &gap) == DuplicateFilter::Verdict::Copy) {
        ++counts_.duplicates;
        std::fprintf(stderr, "mars: %s: dropped a second copy of %s (session %s) on %s\n",
                     options_.me.c_str(), m.id.c_str(), session.c_str(), topic.c_str());
        return std::nullopt;
      }
      if (options_.observe_all) counts_.gaps += gap;
      return m;
    }
  } catch (const nlohmann::json::parse_error& e) {
    reason = std::string("not JSON: ") + e.what();
  } catch (const InputError& e) {
    reason = e.message();
  } catch (const std::exception& e) {
    reason = e.what();
  }
  {
    std::lock_guard lock(mutex_);
    ++(counts_.*count);
  }
  std::fprintf(stderr, "mars: %s: ignored a %s message on %s: %s\n", options_.me.c_str(),
               count == &TransportCounts::forged      ? "forged"
               : count == &TransportCounts::outsiders ? "stranger's"
                                                      : "malformed",
               topic.c_str(), as_text(reason).c_str());
  return std::nullopt;
}

void MqttTransport::Client::on_message(const std::string& topic, const std::string& payload) {
  const TeamTopics::Parsed about = topics_.parse(topic);
  if (about.kind == TeamTopics::Kind::Presence) return on_presence(about.sender, payload);
  if (about.kind == TeamTopics::Kind::Alive) return on_alive(about.sender, payload);
  if (about.kind != TeamTopics::Kind::To) return;  // not ours to read

  std::optional<Message> m = decode(topic, about, payload);
  if (!m) return;
  const bool own_broadcast = about.addressee == "all" && about.sender == options_.me;
  const bool for_me =
      about.addressee == options_.me || (about.addressee == "all" && !own_broadcast);
  if (options_.log && (options_.observe_all || !own_broadcast)) {
    try {
      options_.log(*m);
    } catch (const std::exception& e) {  // must not unwind into libmosquitto
      std::fprintf(stderr, "mars: %s: the message log failed: %s\n", options_.me.c_str(), e.what());
    }
  }
  std::lock_guard lock(mutex_);
  if (for_me || options_.observe_all) ++counts_.received;
  if (!for_me) return;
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

std::string MqttTransport::life_of(const std::string& name) const { return client_->life_of(name); }

bool MqttTransport::wait_for_presence(const std::vector<std::string>& names,
                                      std::chrono::milliseconds timeout) const {
  return client_->wait_for_presence(names, timeout);
}

bool MqttTransport::displaced() const { return client_->displaced(); }

const std::string& MqttTransport::me() const { return client_->me(); }

const std::string& MqttTransport::session() const { return client_->session(); }

TransportCounts MqttTransport::counts() const { return client_->counts(); }

}  // namespace mars::net
