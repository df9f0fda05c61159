#include "net/mqtt_executors.h"

#include <fmt/format.h>
#include <mosquitto.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "net/broker_url.h"
#include "net/mosquitto_api.h"
#include "net/topics.h"

namespace mars::net {

using Clock = std::chrono::steady_clock;

namespace {
constexpr int kQos = 1;
constexpr int kKeepalive = 5;
}  // namespace

// Everything the network thread and mars's thread share is under `mutex_`.
class MqttExecutors::Client {
 public:
  Client(const std::string& url, const std::string& team, std::chrono::milliseconds timeout);
  ~Client();

  void publish(const std::string& agent, const std::string& line);
  // An agent's state as its link reads it.
  struct Inbox {
    std::deque<std::string> lines;
    bool seen_up = false;  // its presence was up once
    bool up = false;
  };
  bool wait_up(const std::string& agent, std::chrono::milliseconds timeout);
  reactive::ExecutorLink::Received receive(const std::string& agent,
                                           std::chrono::milliseconds timeout);
  const std::string& url() const { return url_.text; }
  const TeamTopics& topics() const { return topics_; }

 private:
  void on_connect(int rc);
  void on_subscribe(int mid);
  void on_publish(int mid);
  void on_message(const mosquitto_message& raw);

  BrokerUrl url_;
  TeamTopics topics_;
  const MosquittoApi* mq_ = nullptr;
  mosquitto* mosq_ = nullptr;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool subscribed_ = false;
  int refused_ = 0;
  int subscribe_mid_ = -1;
  std::map<std::string, Inbox> inbox_;
  // QoS 1 publishes not yet acknowledged (an acknowledgement may come before
  // mosquitto_publish returns the mid: then it waits in acked_early_). The last `stop` must
  // reach the broker before mars disconnects.
  std::set<int> unacked_, acked_early_;
};

MqttExecutors::Client::Client(const std::string& url, const std::string& team,
                              std::chrono::milliseconds timeout)
    : url_(parse_broker_url(url)), topics_(team) {
  mq_ = &mosquitto_api();
  // Its own client id per process: mars keeps no session for executors (a run that ends
  // leaves nothing queued for the next).
  const std::string id = fmt::format("mars-{}-executors-{}", team, getpid());
  mosq_ = mq_->mosquitto_new(id.c_str(), /*clean_session=*/true, this);
  if (!mosq_) throw std::bad_alloc();
  mq_->mosquitto_connect_callback_set(
      mosq_, [](mosquitto*, void* self, int rc) { static_cast<Client*>(self)->on_connect(rc); });
  mq_->mosquitto_subscribe_callback_set(mosq_,
                                        [](mosquitto*, void* self, int mid, int, const int*) {
                                          static_cast<Client*>(self)->on_subscribe(mid);
                                        });
  mq_->mosquitto_message_callback_set(mosq_,
                                      [](mosquitto*, void* self, const mosquitto_message* m) {
                                        static_cast<Client*>(self)->on_message(*m);
                                      });
  mq_->mosquitto_publish_callback_set(
      mosq_, [](mosquitto*, void* self, int mid) { static_cast<Client*>(self)->on_publish(mid); });
  mq_->mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);
  const int rc = mq_->mosquitto_connect_async(mosq_, url_.host.c_str(), url_.port, kKeepalive);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO) {
    mq_->mosquitto_destroy(mosq_);
    throw UnavailableError(fmt::format("cannot connect to the MQTT broker at {}: {}", url_.text,
                                       mq_->mosquitto_strerror(rc)));
  }
  mq_->mosquitto_loop_start(mosq_);
  std::unique_lock lock(mutex_);
  const bool ready = changed_.wait_for(lock, timeout, [&] { return subscribed_ || refused_; });
  const int refused = refused_;
  lock.unlock();
  if (!ready || refused) {
    mq_->mosquitto_disconnect(mosq_);
    mq_->mosquitto_loop_stop(mosq_, false);
    mq_->mosquitto_destroy(mosq_);
    throw UnavailableError(refused ? fmt::format("the MQTT broker at {} refused mars: {}",
                                                 url_.text, mq_->mosquitto_connack_string(refused))
                                   : fmt::format("no MQTT broker at {} answered within {} ms",
                                                 url_.text, timeout.count()));
  }
}

MqttExecutors::Client::~Client() {
  {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(2), [&] { return unacked_.empty(); });
  }
  mq_->mosquitto_disconnect(mosq_);
  mq_->mosquitto_loop_stop(mosq_, false);
  mq_->mosquitto_destroy(mosq_);
}

void MqttExecutors::Client::publish(const std::string& agent, const std::string& line) {
  const std::string topic = topics_.executor(agent, "in");
  int mid = 0;
  const int rc = mq_->mosquitto_publish(mosq_, &mid, topic.c_str(), static_cast<int>(line.size()),
                                        line.data(), kQos, false);
  // Not connected: libmosquitto keeps a QoS 1 message and sends it once connected again.
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_NO_CONN) {
    std::fprintf(stderr, "mars: cannot publish on %s at %s: %s\n", topic.c_str(), url_.text.c_str(),
                 mq_->mosquitto_strerror(rc));
    return;
  }
  std::lock_guard lock(mutex_);
  if (!acked_early_.erase(mid)) unacked_.insert(mid);
}

bool MqttExecutors::Client::wait_up(const std::string& agent, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return inbox_[agent].up; });
}

reactive::ExecutorLink::Received MqttExecutors::Client::receive(const std::string& agent,
                                                                std::chrono::milliseconds timeout) {
  using Received = reactive::ExecutorLink::Received;
  std::unique_lock lock(mutex_);
  Inbox& box = inbox_[agent];
  const bool any = changed_.wait_for(
      lock, timeout, [&] { return !box.lines.empty() || (box.seen_up && !box.up); });
  Received r;
  if (!box.lines.empty()) {  // what it said before it went comes first
    r.status = Received::Status::Line;
    r.line = std::move(box.lines.front());
    box.lines.pop_front();
  } else if (any) {
    r.status = Received::Status::Gone;
    r.why = fmt::format("its presence on {} went down (its last will)",
                        topics_.executor(agent, "presence"));
  }
  return r;
}

void MqttExecutors::Client::on_connect(int rc) {
  if (rc != 0) {
    std::lock_guard lock(mutex_);
    refused_ = rc;
    changed_.notify_all();
    return;
  }
  std::string out = topics_.executor("+", "out"), presence = topics_.executor("+", "presence");
  char* subs[] = {out.data(), presence.data()};
  int mid = 0;
  mq_->mosquitto_subscribe_multiple(mosq_, &mid, 2, subs, kQos, 0, nullptr);
  std::lock_guard lock(mutex_);
  subscribe_mid_ = mid;
}

void MqttExecutors::Client::on_subscribe(int mid) {
  std::lock_guard lock(mutex_);
  if (mid == subscribe_mid_) subscribed_ = true;
  changed_.notify_all();
}

void MqttExecutors::Client::on_publish(int mid) {
  std::lock_guard lock(mutex_);
  if (!unacked_.erase(mid)) acked_early_.insert(mid);
  changed_.notify_all();
}

void MqttExecutors::Client::on_message(const mosquitto_message& raw) {
  const auto about = topics_.parse_executor(raw.topic);
  if (!about) return;
  std::string payload(static_cast<const char*>(raw.payload),
                      static_cast<std::size_t>(raw.payloadlen));
  std::lock_guard lock(mutex_);
  Inbox& box = inbox_[about->agent];
  if (about->leaf == "out") {
    box.lines.push_back(std::move(payload));
  } else if (about->leaf == "presence") {
    const nlohmann::json j = nlohmann::json::parse(payload, nullptr, false);
    box.up = j.is_object() && j.value("status", "") == "up";
    if (box.up) box.seen_up = true;
  }
  changed_.notify_all();
}

namespace {

class MqttExecutorLink : public reactive::ExecutorLink {
 public:
  MqttExecutorLink(MqttExecutors::Client& client, std::string agent)
      : client_(client), agent_(std::move(agent)) {}
  std::string describe() const override {
    return fmt::format("{} on {}", client_.topics().executor(agent_, "in"), client_.url());
  }
  bool wait_connected(std::chrono::milliseconds timeout) override {
    return client_.wait_up(agent_, timeout);
  }
  void send(const std::string& line) override { client_.publish(agent_, line); }
  Received receive(std::chrono::milliseconds timeout) override {
    return client_.receive(agent_, timeout);
  }
  void close(std::chrono::milliseconds) override {}  // the executor stays; the stop told it

 private:
  MqttExecutors::Client& client_;
  std::string agent_;
};

}  // namespace

MqttExecutors::MqttExecutors(const std::string& url, const std::string& team,
                             std::chrono::milliseconds connect_timeout)
    : client_(std::make_unique<Client>(url, team, connect_timeout)) {}

MqttExecutors::~MqttExecutors() = default;

std::unique_ptr<reactive::ExecutorLink> MqttExecutors::link(const std::string& agent) {
  check_topic_level("agent name", agent);
  return std::make_unique<MqttExecutorLink>(*client_, agent);
}

}  // namespace mars::net
