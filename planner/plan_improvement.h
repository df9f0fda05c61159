// Improving a plan once a search has found it: action elimination, then a plan
// neighbourhood graph search around the result, repeated while either gains; whenever a
// neighbourhood holds nothing cheaper, the next one is twice as large (Nakhost & Müller,
// ICAPS 2010). It stops at its own time budget, at the caller's limits, or when a
// neighbourhood held every reachable state (the plan is then optimal).
#pragma once

#include <optional>

#include "core/limits.h"
#include "planner/plan_history.h"
#include "sas/task.h"

namespace mars::planner {

struct ImproveOptions {
  // Its own budget of the thread's CPU time, within the caller's limits: `time_s` when
  // set, else the larger of `min_time_s` and `time_fraction` times the CPU time the run has
  // taken so far (the caller's limits count from the start of the run). CPU time, not wall-clock
  // time: on a loaded machine a wall-clock budget buys less work, so the plans found would depend
  // on the load.
  std::optional<double> time_s;
  // Also at most this much wall-clock time (--anytime: its share of a wall-clock limit,
  // which a loaded machine would otherwise let the CPU budget overrun).
  std::optional<double> wall_time_s;
  double min_time_s = 0.25;
  double time_fraction = 0.1;
  // After the search (solve(), not --anytime): once the neighbourhoods stall, LAMA's bounded
  // restarts (planner/anytime_search.h) run in what is left of the same budget, and each
  // plan they find is improved again.
  bool restarts = true;
  // Whether the first phase records `budget_s` (false for an improvement inside a budget
  // recorded before: the default's restarts).
  bool record_budget = true;
  long long first_expansions = 1000;        // states in the first neighbourhood
  std::optional<long long> max_expansions;  // no neighbourhood of more states than this
  // Stop after this many larger neighbourhoods in a row have held nothing cheaper (none:
  // only the budget, the limits and max_expansions stop it).
  std::optional<int> patience;
  // Paths through the neighbourhood may end in a state that satisfies a kernel of the plan
  // and finish with the plan's rest; false: only in goal states, as Nakhost & Müller's.
  bool rejoin_kernels = true;
  double budget_s(const ResourceLimits& limits) const;
};

struct ImproveOutcome {
  bool optimal = false;  // a neighbourhood held the whole reachable state space
  bool stopped = false;  // the budget or a limit ended it, not the neighbourhood size
};

// Improves `history`'s best plan (there must be one), recording each phase in it.
ImproveOutcome improve_plan(const sas::Task& task, const ImproveOptions& options,
                            ResourceLimits& limits, PlanHistory& history);

}  // namespace mars::planner
