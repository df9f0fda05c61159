#include "net/mqtt_executors.h"

#include <fmt/format.h>
#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "net/broker_url.h"
#include "net/mqtt_connection.h"
#include "net/topics.h"

namespace mars::net {

using Clock = std::chrono::steady_clock;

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
  void on_message(const std::string& topic, const std::string& payload);

  BrokerUrl url_;
  TeamTopics topics_;
  std::unique_ptr<MqttConnection> connection_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Inbox> inbox_;
};

MqttExecutors::Client::Client(const std::string& url, const std::string& team,
                              std::chrono::milliseconds timeout)
    : url_(parse_broker_url(url)), topics_(team) {
  MqttConnection::Options options;
  options.url = url_;
  // Its own client id per process: mars keeps no session for executors (a run that ends
  // leaves nothing queued for the next).
  options.client_id = fmt::format("mars-{}-executors-{}", team, getpid());
  options.subscriptions = {topics_.executor("+", "out"), topics_.executor("+", "presence")};
  connection_ = std::make_unique<MqttConnection>(
      std::move(options), MqttConnection::Handlers{
                              {}, {}, [this](const std::string& topic, const std::string& payload) {
                                on_message(topic, payload);
                              }});
  connection_->start();
  const int refused = connection_->wait_subscribed(Clock::now() + timeout);
  if (refused != 0) {
    const std::string why = refused > 0 ? connection_->connack_text(refused) : std::string();
    connection_.reset();
    throw UnavailableError(
        refused > 0 ? fmt::format("the MQTT broker at {} refused mars: {}", url_.text, why)
                    : fmt::format("no MQTT broker at {} answered within {} ms", url_.text,
                                  timeout.count()));
  }
}

// The last `stop` must reach the broker before mars disconnects; the network thread ends
// before what its callbacks use.
MqttExecutors::Client::~Client() {
  connection_->flush(std::chrono::seconds(2));
  connection_.reset();
}

void MqttExecutors::Client::publish(const std::string& agent, const std::string& line) {
  connection_->publish(topics_.executor(agent, "in"), line, false);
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

void MqttExecutors::Client::on_message(const std::string& topic, const std::string& payload) {
  const auto about = topics_.parse_executor(topic);
  if (!about) return;
  std::lock_guard lock(mutex_);
  Inbox& box = inbox_[about->agent];
  if (about->leaf == "out") {
    box.lines.push_back(payload);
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
