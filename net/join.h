// Joining a team on a broker, before the party's own client connects:
//   - a probe client reads the retained presence under the party's name; when it says up,
//     the probe listens for that life's heartbeats for Liveness::kSilence, and a life that
//     is heard is alive: the name is taken (RefusedError, exit 37);
//   - the session the broker kept for the name's last life (its queued messages) is
//     forgotten: a clean connect under that life's client id.
// It is also where a broker that is not there, or refuses the credentials, is noticed.
#pragma once

#include <chrono>
#include <string>

#include "core/error.h"
#include "net/broker_credentials.h"
#include "net/broker_url.h"
#include "net/mosquitto_api.h"
#include "net/presence.h"
#include "net/topics.h"

namespace mars::net {

// The TLS and password settings on a new client; "" or why they cannot be set.
std::string apply_credentials(const MosquittoApi& mq, mosquitto* m, const BrokerUrl& url,
                              const BrokerCredentials& credentials);

// The error for a CONNACK refusal (bad credentials, not authorised).
RefusedError refused_error(const BrokerUrl& url, const std::string& name, const std::string& why);

struct JoinCheck {
  const BrokerUrl& url;
  const TeamTopics& topics;
  const std::string& name;
  const BrokerCredentials& credentials;
  const Life& life;  // the joining one's
  int keepalive = 5;
  std::chrono::steady_clock::time_point deadline;  // for reaching the broker
};

// Throws UnavailableError (no broker within the deadline), RefusedError (credentials, or
// the name is taken) or UsageError (credentials that cannot be set).
void check_name_and_clear(const MosquittoApi& mq, const JoinCheck& join);

// Connects with a clean session under `client`, and leaves: the broker drops what it kept
// for that client id. Best effort: a broker that is not there is left alone.
void forget_session(const MosquittoApi& mq, const BrokerUrl& url,
                    const BrokerCredentials& credentials, const std::string& client,
                    std::chrono::steady_clock::time_point deadline);

}  // namespace mars::net
