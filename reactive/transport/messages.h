// What the parts of the execution architecture say to each other (the paper's Fig. 2):
// Control starts each tick with what the sensors read, an agent's monitor checks its
// monitor parameters and its executor acts, reactive planners ask each other for help and
// answer, the planning agent sends a new plan. Each is a Message with a JSON form, passed
// through a Transport: in process (a cooperative bus, reactive/transport/bus.h) or over an MQTT
// broker (net/). The protocol is in docs/messages.md.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mars::reactive {

enum class MessageKind {
  Tick,           // control -> all: a tick starts; the world as the sensors read it
  Execute,        // a monitor -> its executor (one monitor for several executors)
  Act,            // an executor -> control: run this action in the world
  Sensed,         // control -> all: the action ran; the world as the sensors read it after
  Observation,    // an executor -> its monitor: what it sensed (one monitor, several executors)
  Discrepancy,    // a monitor -> its reactive planner: a monitor parameter does not hold
  Recovery,       // a reactive planner -> all: the actions that lead back onto the plan
  HelpRequest,    // a reactive planner -> another agent: make these fluents true
  HelpAnswer,     // that agent -> the asking one: whether it can, how, and at what cost
  ReplanRequest,  // a reactive planner -> its planning agent
  NewPlan,        // a planning agent -> all
  Event,          // the world changed by itself (an exogenous event; not sent by an agent)
  TickDone,       // the agent whose turn it was -> control: done, and any failure it handled
  Stop,           // control -> all: the run is over
  Turn,           // control -> one party: check your monitor parameters, or act
};
const char* message_kind_name(MessageKind kind);
// The kind named `name`, or nullopt.
std::optional<MessageKind> message_kind_of(const std::string& name);

struct Message {
  MessageKind kind = MessageKind::Event;
  int tick = 0;
  std::string from;  // "control", "world", an agent's name, a planning agent
  std::string to;    // a party's name, or "all"
  // Timings (which differ from run to run) are only in body["time"]: without it, two runs
  // with the same seed say the same, byte for byte.
  nlohmann::json body = nlohmann::json::object();
  std::string id;  // "<from>#<n>": set by the transport that sends it; duplicates share it

  nlohmann::json to_json() const;
  // Throws InputError naming `where` (a topic, a file) and the key that is wrong.
  static Message from_json(const nlohmann::json& json, const std::string& where);
};

// Microseconds on the machine's monotonic clock (CLOCK_MONOTONIC: the same in every
// process of one machine). A message's sender puts it in body.time.sent_us, so whoever logs
// it can tell how long it travelled.
long long monotonic_us();
void stamp_sent(Message& message);

// Everything a party says goes through one of these. A party receives the messages
// addressed to its name and those to "all", each once, in the order they were sent.
class Transport {
 public:
  virtual ~Transport() = default;
  // Sends to message.to; sets message.id. Never blocks on the addressee.
  virtual void send(Message message) = 0;
  // The next message for `me` (or "all"), waiting at most `timeout`; nullopt when none came.
  virtual std::optional<Message> receive(const std::string& me,
                                         std::chrono::milliseconds timeout) = 0;
  // Lets the parties that share this process catch up on what they were sent (in process:
  // runs them until none has a message waiting). Parties in other processes run anyway.
  virtual void settle() {}
  // Whether a message can still come after receive() returned none: over a broker, yes
  // (another process sends it when it is ready); in process, no (InProcessBus).
  virtual bool may_deliver_later() const { return true; }
  // Whether the party `name` is there to answer (it said so and has not gone). A transport
  // that cannot lose parties says true.
  virtual bool present(const std::string& name) const {
    (void)name;
    return true;
  }
  // Which life of the party `name` this is: another one after it restarted (over MQTT the
  // session of its transport), "" when the transport cannot tell (in process: never).
  virtual std::string life_of(const std::string& name) const {
    (void)name;
    return {};
  }
};

}  // namespace mars::reactive
