// A sequential plan as a team's schedule on a common clock (the paper's section 3.2): the
// causal links of the plan (which step, or the initial state, gives each precondition and
// goal its value), the steps on a clock where a step starts once every step it interferes
// with has ended, and from the links the monitor parameters <v, d, t_s, t_e> an agent
// checks: variable v must hold value d from t_s to t_e.
#pragma once

#include <vector>

#include "sas/task.h"

namespace mars::reactive {

inline constexpr int kInitialState = -1;  // a link's producer: the initial state
inline constexpr int kGoal = -1;          // a link's consumer: the goal

struct CausalLink {
  int producer;  // plan step index (0-based), or kInitialState
  int consumer;  // plan step index, or kGoal
  sas::Fact fact;
};

struct Schedule {
  // Step i runs over [time[i], time[i] + 1). Two steps that touch a common variable, one
  // of them writing it, never share a time, and keep their plan order: so any order of the
  // steps of one time, and steps of one time run together, give the plan's outcome. An
  // agent does one thing at a time: its steps keep their plan order on distinct times.
  std::vector<int> time;
  int makespan = 0;                     // last time + 1 (0 for the empty plan)
  std::vector<std::vector<int>> after;  // per step: the earlier steps it must follow
  // Per step: the steps of other agents (or of no agent) it must wait for; its own
  // agent's earlier steps come before it anyway.
  std::vector<std::vector<int>> waits;
  std::vector<CausalLink> links;
};

// `plan` must be executable from the task's initial state (planner::execute checks that).
// `owner` (per operator: its agent, or -1; empty: no agents) makes each agent a unary
// resource.
Schedule schedule_plan(const sas::Task& task, const std::vector<int>& plan,
                       const std::vector<int>& owner = {});

// A monitor parameter: the fact must hold over [from, to] (clock times, inclusive), from
// the end of its producer (0 for the initial state) to the start of its consumer (the
// makespan for a goal).
struct MonitorParameter {
  sas::Fact fact;
  int from = 0;
  int to = 0;
  int producer = kInitialState;
  int consumer = kGoal;
};

MonitorParameter monitor_of(const Schedule& schedule, const CausalLink& link);

// The plan's steps in the schedule's order: by time, and within one time in `reverse`
// plan order when asked (to check that the order within a time does not matter).
std::vector<int> linearize(const Schedule& schedule, const std::vector<int>& plan,
                           bool reverse_within_time);

}  // namespace mars::reactive
