// What the parts of one party (executor, monitor, reactive planner, planning agent) share:
// who the party is, the team's plan and its progress (the same on every party: each learns
// of every step done and every new plan from the broadcasts), the world as the sensors read
// it last, what the last planning call cost, the actions it no longer trusts, and the
// transport it speaks through.
#pragma once

#include <deque>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/execution/agent_options.h"
#include "reactive/execution/agent_plan.h"
#include "reactive/transport/messages.h"
#include "reactive/transport/protocol.h"

namespace mars::reactive {

class PartyContext {
 public:
  PartyContext(Party party, sas::PddlText pddl, AgentOptions options, Transport& transport,
               ResourceLimits& limits);

  const std::string& name() const { return party.name; }
  std::string own_agent() const;  // the agent whose lane the T' keeps; "" for all
  // The agents (indices into the plan's team) whose steps this party monitors: its own, or
  // every agent's for one monitor.
  std::vector<int> monitored_agents() const;

  template <typename Body>
  void send(MessageKind kind, const std::string& to, const Body& body) {
    send_json(kind, to, to_body(body));
  }
  // The PDDL actions of `ops` in `task`.
  static std::vector<std::string> actions_of(const sas::Task& task, const std::vector<int>& ops);
  // The T' of this party on the current plan (built at the first call, and counted in
  // tprime_cost).
  RepairContext& repair_context();
  // Takes `next` as the team's plan (a new plan, a recovery, a plan rebased after a delay):
  // with `by_schedule`, its steps in the schedule's order, so that the steps done are the
  // first ones as long as every agent keeps to the schedule.
  void take_plan(AgentPlan next, bool by_schedule = true);
  // The world as this party reads it: without the atoms it found irrelevant.
  std::vector<std::string> relevant_world() const;
  // The expansions a reactive search may spend: no more than replanning cost.
  long long search_budget() const;
  // The work the party's next T' may spend (ExtendOptions::work_budget): a multiple
  // (AgentOptions::tprime_budget) of the last planning call's expansions; -1: no bound.
  long long tprime_budget() const;

  Party party;
  sas::PddlText pddl;  // the problem as first given
  AgentOptions options;
  std::string lead;  // the party that makes the first plan (parties_of's first)
  Transport& transport;
  ResourceLimits& limits;
  std::optional<AgentPlan> plan;
  int plan_version = 0;                 // plans taken so far
  std::vector<std::string> world;       // the atoms the sensors read last
  std::set<std::string> ignored_atoms;  // atoms outside the task that no step or goal needs
  std::deque<Message> backlog;          // came in while waiting for help answers
  int tick = 0;
  PlanningCost last_planning;  // of the plan's last planning call (any party's)
  // What this party's T's cost: the first (preparation: before the first tick) and those on
  // later plans (rebuilds), in seconds and in this thread's CPU seconds.
  struct TPrimeCost {
    int built = 0;
    double first_s = 0, first_cpu_s = 0;
    double later_s = 0, later_cpu_s = 0;
    int model_groundings = 0;  // of the failure model, for those T's
  };
  TPrimeCost tprime_cost;
  // Per action: how often in a row it had no effect; from two on it is not trusted.
  std::map<std::string, int> no_effect_in_a_row;
  std::set<std::string> distrusted() const;

 private:
  void send_json(MessageKind kind, const std::string& to, nlohmann::json body);

  // The failure model grounded on the PDDL of the plan's task, kept from one T' to the next
  // while that PDDL stays the same (a recovery: the same problem, another initial state).
  std::shared_ptr<const GroundModel> grounded_failures_;
  const FailureModel* grounded_model_ = nullptr;
  sas::PddlText grounded_on_;
};

}  // namespace mars::reactive
