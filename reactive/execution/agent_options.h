// Who takes part in a run and how each party is set up: the strategy (the paper's, or the
// replanning baseline), the composition of the parties (the paper's section 2), their roles,
// and what their reactive and planning agents may spend.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "reactive/team/assist.h"
#include "reactive/tprime/transition_system.h"
#include "reactive/transport/protocol_words.h"

namespace mars::reactive {

enum class Strategy { Paper, Replan };
Strategy parse_strategy(const std::string& name);  // paper, replan; UsageError

// The paper's section 2: every party with its own planning and execution agent (Fig. 1),
// or one monitor (with the reactive and the planning agent) for several executors.
enum class Composition { Parties, OneMonitor };
Composition parse_composition(const std::string& name);  // parties, one-monitor; UsageError
const char* composition_name(Composition composition);

enum class Role { Agent, Monitor, Executor };
const char* role_name(Role role);
Role parse_role(const std::string& name);  // agent, monitor, executor; UsageError

inline constexpr const char* kMonitorName = "monitor";
inline constexpr const char* kControlName = "control";

struct AgentOptions {
  std::vector<std::string> team;  // the agents; empty: one agent that owns every operator
  Composition composition = Composition::Parties;
  Strategy strategy = Strategy::Paper;
  Policy policy = Policy::KeepGoals;
  ExtendOptions extend;  // agent and team are set per agent
  // Each call of the planning agent: a replan that cannot find a plan in this time gives up
  // (the run ends without the goal) rather than holding the team for minutes.
  double plan_time_limit_s = 30;
  std::chrono::milliseconds help_timeout{10000};  // for each helper's answer
  // What a reactive planner may spend on one search (its online search, a helper's search
  // for the fluents): past it, the failure goes on to the next in the paper's order. Large
  // tasks make each state's heuristic costly, and a repair slower than replanning defeats
  // its purpose.
  double reactive_time_limit_s = 1.0;
  // With a failure model, a T' may spend this many times the expansions of the plan's
  // planning call (its seed searches and the model's seeding, most likely seeds first);
  // 0: no bound.
  double tprime_budget = 32;
  // The lead's first plan as given (`mars agent PLAN.json`); empty: its planning agent plans.
  std::vector<std::string> first_plan;
  long long first_plan_cost = 0;
};

// The parties a run has: names and roles, the lead (who makes the first plan) first.
struct Party {
  std::string name;
  Role role = Role::Agent;
};
std::vector<Party> parties_of(const AgentOptions& options);

// A failure as the party that met it handles it, and reports it to Control.
struct Failure {
  std::string what;
  FixedBy fixed_by = FixedBy::NotFixed;
  double deliberation_s = 0;      // wall clock, the helpers' answers included
  double deliberation_cpu_s = 0;  // this thread's CPU (in process: the helpers' too)
  std::string reason;
};

}  // namespace mars::reactive
