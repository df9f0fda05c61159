// What the parts of the execution architecture say to each other (the paper's Fig. 2):
// Control sends an action to an agent's executor, the executor reports what it sensed,
// the monitor reports a discrepancy to the reactive planner, reactive planners ask each
// other for help and answer, the planning agent sends a new plan. Each is a Message with a
// JSON form, passed through a Transport; the in-process one delivers in order and keeps
// the log that `mars simulate --events` writes. A broker transport plugs in here.
#pragma once

#include <deque>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace mars::reactive {

enum class MessageKind {
  Execute,      // control -> executor: run this action
  Observation,  // executor -> monitor: the state sensed after it
  Discrepancy,  // monitor -> reactive planner: a monitor parameter does not hold
  Recovery,     // reactive planner -> monitor: the actions that lead back onto the plan
  HelpRequest,  // reactive planner -> the other agents: make these fluents true
  HelpAnswer,   // an agent's reactive planner -> the asking one
  ReplanRequest,
  NewPlan,  // planning agent -> every agent
  Event,    // the world changed by itself (an exogenous event; not sent by an agent)
};
const char* message_kind_name(MessageKind kind);

struct Message {
  MessageKind kind = MessageKind::Event;
  int tick = 0;
  std::string from;  // "control", "world", an agent's name, "planner"
  std::string to;    // an agent's name, "all", "control"
  nlohmann::json body = nlohmann::json::object();
  nlohmann::json to_json() const;
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual void send(const Message& message) = 0;
  // The next message for `to` (in the order sent), or nullopt when none is waiting.
  virtual std::optional<Message> receive(const std::string& to) = 0;
};

// In order, in memory; every message is also handed to `log` (the events file).
class InProcessTransport : public Transport {
 public:
  explicit InProcessTransport(std::function<void(const Message&)> log = {})
      : log_(std::move(log)) {}
  void send(const Message& message) override;
  std::optional<Message> receive(const std::string& to) override;

 private:
  std::function<void(const Message&)> log_;
  std::deque<Message> queue_;
};

}  // namespace mars::reactive
