// The execution architecture of the paper (section 2.1, Fig. 2) as a simulation: Control
// (the clock, the agents, termination), the Simulation (the true world, PDDL atoms with
// the validator's semantics), and per agent an executor, a monitor that checks the monitor
// parameters the planning side selected (the kernel of the step about to run, or the
// preconditions of a recovery action), and a reactive planner (its own T'). On a
// discrepancy: the agent's reactive planner, then the other agents (`assist`), then the
// planning agent replans from the world; `Strategy::Replan` replans at every failure.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/assist.h"
#include "reactive/messages.h"
#include "reactive/scenario.h"
#include "reactive/transition_system.h"
#include "sas/load.h"

namespace mars::reactive {

enum class Strategy { Paper, Replan };
Strategy parse_strategy(const std::string& name);  // paper, replan; UsageError

// How a failure was fixed.
enum class FixedBy { TPrime, Online, OtherAgent, Replan, NotFixed };
const char* fixed_by_name(FixedBy by);

struct SimulateOptions {
  std::vector<std::string> agents;  // empty: one agent that owns every operator
  Strategy strategy = Strategy::Paper;
  Policy policy = Policy::KeepGoals;
  int max_ticks = 1000;
  std::vector<ScenarioEvent> scenario;
  RandomFailures random;
  ExtendOptions extend;           // agent and team are set per agent
  double plan_time_limit_s = 60;  // each call of the planning agent
};

struct FailureRecord {
  int tick = 0;
  std::string agent;
  std::string what;  // "no-effect", "discrepancy"
  FixedBy fixed_by = FixedBy::NotFixed;
  double deliberation_s = 0;  // the reactive planner's, the helpers' and the planner's time
};

struct SimulateResult {
  bool goal_reached = false;
  int ticks = 0;
  long long executed_cost = 0;  // of the actions that ran (failed ones included)
  long long plan_cost = 0;      // of the first plan
  int plans_made = 0;           // the first one and every replan
  double preparation_s = 0;     // before execution: the first plan and the agents' T's
  std::vector<FailureRecord> failures;
  std::string reason;       // why it stopped without the goal
  bool limit_hit = false;   // --time-limit / --memory-limit stopped it (exit 23 / 22)
  bool memory_hit = false;  // it was the memory limit
  nlohmann::json summary() const;
};

// Plans from the problem in `pddl`, then runs the loop. Every message goes through
// `transport`. Throws InputError / UsageError for bad input before the run starts.
SimulateResult simulate(const sas::PddlText& pddl, const SimulateOptions& options,
                        Transport& transport, ResourceLimits& limits);

}  // namespace mars::reactive
