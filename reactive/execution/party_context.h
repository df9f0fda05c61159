// What the parts of one party (executor, monitor, reactive planner, planning agent) share:
// who the party is, the team's plan and the queue of actions still to run (the same on
// every agent: each learns of every change from the broadcasts), the world as the sensors
// read it last, and the transport it speaks through.
#pragma once

#include <deque>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/execution/agent_options.h"
#include "reactive/execution/agent_plan.h"
#include "reactive/transport/messages.h"
#include "reactive/transport/protocol.h"

namespace mars::reactive {

// An action still to run.
struct QueuedAction {
  std::string action;
  int plan_index;  // the plan step it is (0-based), or -1 for a recovery action
};

class PartyContext {
 public:
  PartyContext(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
               ResourceLimits& limits);

  const std::string& name() const { return party.name; }
  bool is_lead() const { return lead == party.name; }
  std::string own_agent() const;  // the agent whose lane the T' keeps; "" for all
  bool heads_queue() const;       // the next action is this party's to monitor
  std::string owner_of(const std::string& action) const;

  template <typename Body>
  void send(MessageKind kind, const std::string& to, const Body& body) {
    send_json(kind, to, to_body(body));
  }
  // The queue: a recovery, then the plan from `resume_step` on.
  void load_queue(const std::vector<std::string>& recovery, int resume_step);
  // The PDDL actions of `ops` in `task`.
  static std::vector<std::string> actions_of(const sas::Task& task, const std::vector<int>& ops);
  // The T' of this party on the current plan (built at the first call).
  RepairContext& repair_context() { return plan->context(own_agent(), options.extend); }

  Party party;
  sas::PddlText pddl;  // the problem as first given
  AgentOptions options;
  std::string lead;  // the party that makes the first plan (parties_of's first)
  Transport& transport;
  ResourceLimits& limits;
  std::optional<AgentPlan> plan;
  std::deque<QueuedAction> queue;  // the actions still to run: a recovery, then the plan
  std::vector<std::string> world;  // the atoms the sensors read last
  std::deque<Message> backlog;     // came in while waiting for help answers
  int tick = 0;

 private:
  void send_json(MessageKind kind, const std::string& to, nlohmann::json body);
};

}  // namespace mars::reactive
