#include "net/mqtt_connection.h"

#include <fmt/format.h>
#include <mosquitto.h>

#include "core/error.h"
#include "net/join.h"
#include "net/mosquitto_api.h"

namespace mars::net {

MqttConnection::MqttConnection(Options options, Handlers handlers)
    : options_(std::move(options)), handlers_(std::move(handlers)) {
  mq_ = &mosquitto_api();
  mosq_ = mq_->mosquitto_new(options_.client_id.c_str(), options_.clean_session, this);
  if (!mosq_) throw std::bad_alloc();
  if (const std::string why = apply_credentials(*mq_, mosq_, options_.url, options_.credentials);
      !why.empty()) {
    mq_->mosquitto_destroy(mosq_);
    throw UsageError(fmt::format("the broker credentials for {}: {}", options_.url.text, why));
  }
  mq_->mosquitto_connect_callback_set(mosq_, [](mosquitto*, void* self, int rc) {
    static_cast<MqttConnection*>(self)->on_connect(rc);
  });
  mq_->mosquitto_disconnect_callback_set(mosq_, [](mosquitto*, void* self, int rc) {
    static_cast<MqttConnection*>(self)->on_disconnect(rc);
  });
  mq_->mosquitto_subscribe_callback_set(mosq_,
                                        [](mosquitto*, void* self, int mid, int, const int*) {
                                          static_cast<MqttConnection*>(self)->on_subscribe(mid);
                                        });
  mq_->mosquitto_publish_callback_set(mosq_, [](mosquitto*, void* self, int mid) {
    static_cast<MqttConnection*>(self)->on_publish(mid);
  });
  mq_->mosquitto_message_callback_set(mosq_,
                                      [](mosquitto*, void* self, const mosquitto_message* m) {
                                        static_cast<MqttConnection*>(self)->on_message(*m);
                                      });
  if (options_.will)
    mq_->mosquitto_will_set(mosq_, options_.will->topic.c_str(),
                            static_cast<int>(options_.will->payload.size()),
                            options_.will->payload.data(), 1, true);
  if (options_.reconnect_delay)
    mq_->mosquitto_reconnect_delay_set(mosq_, options_.reconnect_delay->first,
                                       options_.reconnect_delay->second, false);
  // Small messages at once: with Nagle's algorithm and the peer's delayed ACKs each one
  // waited about 40 ms (bench/fleet.py measured 44 ms per message before this).
  mq_->mosquitto_int_option(mosq_, MOSQ_OPT_TCP_NODELAY, 1);
}

void MqttConnection::start() {
  // A refused TCP connect is retried by the network thread; anything else is final.
  const int rc = mq_->mosquitto_connect_async(mosq_, options_.url.host.c_str(), options_.url.port,
                                              options_.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO)
    throw UnavailableError(fmt::format("cannot connect to the MQTT broker at {}: {}",
                                       options_.url.text, mq_->mosquitto_strerror(rc)));
  mq_->mosquitto_loop_start(mosq_);
  started_ = true;
}

MqttConnection::~MqttConnection() {
  if (started_) {
    mq_->mosquitto_disconnect(mosq_);
    mq_->mosquitto_loop_stop(mosq_, false);
  }
  mq_->mosquitto_destroy(mosq_);
}

int MqttConnection::wait_subscribed(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  if (!changed_.wait_until(lock, deadline, [&] { return subscribed_ || refused_; })) return -1;
  return refused_;
}

std::string MqttConnection::connack_text(int code) const {
  return mq_->mosquitto_connack_string(code);
}

void MqttConnection::publish(const std::string& topic, const std::string& payload, bool retain,
                             int qos) {
  int mid = 0;
  const int rc = mq_->mosquitto_publish(
      mosq_, &mid, topic.c_str(), static_cast<int>(payload.size()), payload.data(), qos, retain);
  // While the connection is down, libmosquitto 2.0 keeps a QoS 1 message in its queue (and
  // sends it once connected again) but says MOSQ_ERR_NO_CONN: that is not a failure here.
  // tests/net checks that such a message arrives.
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_NO_CONN)
    throw UnavailableError(fmt::format("cannot publish on {} at {}: {}", topic, options_.url.text,
                                       mq_->mosquitto_strerror(rc)));
  if (qos == 0) return;
  std::lock_guard lock(mutex_);
  if (!acked_early_.erase(mid)) unacked_.insert(mid);
}

std::size_t MqttConnection::flush(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return unacked_.empty(); });
  return unacked_.size();
}

void MqttConnection::on_connect(int rc) {
  if (rc != 0) {
    std::lock_guard lock(mutex_);
    refused_ = rc;
    changed_.notify_all();
    return;
  }
  // After a broker restart the session may be lost (no persistence): subscribe again.
  std::vector<std::string> topics = options_.subscriptions;
  std::vector<char*> subs;
  for (std::string& t : topics) subs.push_back(t.data());
  int mid = 0;
  mq_->mosquitto_subscribe_multiple(mosq_, &mid, static_cast<int>(subs.size()), subs.data(), 1, 0,
                                    nullptr);
  {
    std::lock_guard lock(mutex_);
    subscribe_mid_ = mid;
  }
  if (handlers_.connected) handlers_.connected();
}

void MqttConnection::on_disconnect(int rc) {
  {
    std::lock_guard lock(mutex_);
    subscribed_ = false;
    changed_.notify_all();
  }
  if (handlers_.disconnected) handlers_.disconnected(rc);
}

void MqttConnection::on_subscribe(int mid) {
  std::lock_guard lock(mutex_);
  if (mid == subscribe_mid_) subscribed_ = true;
  changed_.notify_all();
}

void MqttConnection::on_publish(int mid) {
  std::lock_guard lock(mutex_);
  if (!unacked_.erase(mid)) acked_early_.insert(mid);
  changed_.notify_all();
}

void MqttConnection::on_message(const mosquitto_message& raw) {
  if (!handlers_.message) return;
  handlers_.message(raw.topic, std::string(static_cast<const char*>(raw.payload),
                                           static_cast<std::size_t>(raw.payloadlen)));
}

}  // namespace mars::net
