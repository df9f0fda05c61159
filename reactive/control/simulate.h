// The execution architecture of the paper (section 2.1, Fig. 2). Control keeps the clock
// and runs the protocol of docs/messages.md with the parties of
// reactive/execution/agent_node.h in a world (control/world.h): the Simulation's true world
// (control/simulation.h), or what external executors report (control/external_world.h).
// Each tick it tells every party what the sensors read, the party whose action is next
// checks its monitor parameters and acts (or repairs, asks the others, replans), and the
// world runs the action.
#pragma once

#include <chrono>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/limits.h"
#include "reactive/control/scenario.h"
#include "reactive/control/world.h"
#include "reactive/execution/agent_node.h"
#include "reactive/transport/bus.h"
#include "reactive/transport/messages.h"
#include "reactive/transport/protocol.h"
#include "sas/pddl_text.h"

namespace mars::reactive {

struct SimulateOptions {
  AgentOptions parties;  // the team, the composition, the strategy and what the agents use
  int max_ticks = 1000;
  std::vector<ScenarioEvent> scenario;
  RandomFailures random;
  // Each tick lasts at least this long (0: as fast as the parties go): a run paced like
  // the field, or slow enough to watch.
  double tick_seconds = 0;
  // How long Control waits for the party whose turn it is (its deliberation included).
  std::chrono::milliseconds reply_timeout{180000};
  // Over a broker, when the team has no plan without a party that is gone: how long Control
  // waits for it to come back (a `mars agent` started again) before the run ends.
  std::chrono::milliseconds return_wait{30000};
};

struct FailureRecord {
  int tick = 0;
  std::string agent;
  std::string what;  // "no effect: ...", "a monitor parameter does not hold before ..."
  FixedBy fixed_by = FixedBy::NotFixed;
  double deliberation_s = 0;      // the reactive planner's, the helpers' and the planner's time
  double deliberation_cpu_s = 0;  // the failing agent's CPU (in process: the helpers' too)
};

struct SimulateResult {
  bool goal_reached = false;
  int ticks = 0;
  long long executed_cost = 0;            // of the actions that ran (failed ones included)
  long long plan_cost = 0;                // of the first plan
  int plans_made = 0;                     // the first one and every replan
  double preparation_s = 0;               // before execution: the first plan and the lead's T'
  std::map<std::string, Timings> agents;  // what each party reported at the end
  std::vector<FailureRecord> failures;
  std::string reason;        // why it stopped without the goal
  bool limit_hit = false;    // --time-limit / --memory-limit stopped it (exit 23 / 22)
  bool memory_hit = false;   // it was the memory limit
  bool unavailable = false;  // a party did not answer in time (exit 35)
  int makespan = 0;          // of the first plan's schedule
  // Per agent, per tick: what it did ('a' an action of its plan, 'n' one without effect,
  // 'f' a failure handled, 'w' waiting for others, '.' nothing left to do).
  std::map<std::string, std::string> timeline;
  std::vector<std::string> lost;  // parties that went away during the run (and are away)
  // Parties that came back after they were lost, or restarted (over a broker): each time.
  std::vector<std::string> rejoined;
  // The first plan as scheduled, step by step: what the run is drawn against
  // (control/run_report.h).
  struct PlannedStep {
    std::string agent;
    std::string action;
    int start = 0;  // its tick on the schedule's clock
  };
  std::vector<PlannedStep> planned;

  // What the summary and the picture of a run count (typed, so that neither reads the
  // other's JSON back).
  const char* status() const { return goal_reached ? "goal-reached" : "failed"; }
  double deliberation_total_s() const;
  double deliberation_cpu_total_s() const;
  double rebuild_total_s() const;  // T's rebuilt and tasks grounded while the plan ran
  // CPU seconds: every party's first T' (preparation); the T's built again on later plans
  // and the tasks of others' plans (rebuild); those two and the deliberation (total).
  double preparation_cpu_s() const;
  double rebuild_cpu_s() const;
  double cpu_total_s() const;
  // Ticks an agent of `timeline` was busy (acting, or handling a failure) and idle.
  static int busy_ticks(const std::string& line);
  nlohmann::json summary() const;
};

// Control in `world` over `transport`; the parties of options.parties take part elsewhere
// (on the same bus, or as `mars agent` processes over a broker). Throws InputError /
// UsageError for bad input before the run starts.
SimulateResult run_control(const sas::PddlText& pddl, const SimulateOptions& options,
                           Transport& transport, ResourceLimits& limits, World& world);
// The same in the Simulation of options.scenario and options.random.
SimulateResult run_control(const sas::PddlText& pddl, const SimulateOptions& options,
                           Transport& transport, ResourceLimits& limits);

// Everything in one process: every party joins `bus`, then Control runs in `world`.
SimulateResult run_in_process(const sas::PddlText& pddl, const SimulateOptions& options,
                              InProcessBus& bus, ResourceLimits& limits, World& world);
// The same in the Simulation.
SimulateResult simulate(const sas::PddlText& pddl, const SimulateOptions& options,
                        InProcessBus& bus, ResourceLimits& limits);

}  // namespace mars::reactive
