// How the plan `mars plan` answers with came to be: each phase (a search, action
// elimination, a plan-neighbourhood search, a restart) with its plan's cost and the best
// cost after it, and which phase found the best plan. A listener hears of every better plan
// as soon as it is found, so `mars plan --anytime` can write it out at once. plan.json's
// search.phases is phases_to_json() of it.
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/limits.h"
#include "planner/plan.h"

namespace mars::planner {

// One phase: what it found, and what it was (the members it has; none of the others).
struct PlanPhase {
  PlanPhase(std::string name = {}) : phase(std::move(name)) {}  // a phase by its name
  std::string phase;  // "search", "action-elimination", "plan-neighbourhood", "lazy-greedy", ...
  std::optional<long long> cost;           // of its own plan; none when it found none
  std::optional<long long> best_cost;      // of the best plan after it
  std::optional<std::size_t> length;       // of the best plan after it
  double time_s = 0;                       // when it ended, from the history's start
  double cpu_s = 0;                        // the thread's CPU time then (improvement budgets)
  std::optional<std::string> search;       // a search: its name
  std::optional<long long> expanded;       // a search, a restart, a neighbourhood
  std::optional<int> weight;               // a restart (0: greedy)
  std::optional<long long> bound;          // a restart: the best cost it had to beat
  std::optional<std::string> stopped_by;   // a restart a limit stopped: "time", "memory"
  bool in_budget = false;                  // a restart within an improvement's budget
  std::optional<long long> neighbourhood;  // a neighbourhood: its size
  std::optional<int> graph_states;
  std::optional<double> budget_s;  // the first action elimination of an improvement
};

// [{"phase", "cost" (null when none), "best_cost", "length", "time_s", "cpu_s", and the
//   members the phase has}]
nlohmann::json phases_to_json(const std::vector<PlanPhase>& phases);

struct PlanHistory {
  using Listener = std::function<void(const Plan& best, const PlanHistory& history)>;
  explicit PlanHistory(Listener on_better = {}) : listener(std::move(on_better)) {}

  // Records `phase` (its name and what it was) as ended now with `plan` (none: it found no
  // plan). A plan cheaper than the best so far (or as cheap and shorter) becomes the best,
  // and the listener hears of it. Returns whether it did.
  bool record(PlanPhase phase, const std::optional<Plan>& plan);
  double elapsed_seconds() const { return timer.seconds(); }

  Listener listener;
  Timer timer;
  double cpu_start_s = thread_cpu_seconds();
  std::optional<Plan> best;
  std::string found_by;  // the phase that found the best plan; empty when there is none
  std::vector<PlanPhase> phases;
};

}  // namespace mars::planner
