// The temporal planner's entry point: find a plan for a temporal task, schedule it, and
// shorten its makespan within the budget.
//
// Finding: the compressed task (compressed_task.h) with the classical planner first, since
// it is much the stronger search where no action must run while another one runs; then, or
// at once when the compressed task has no plan (required concurrency), the search over snap
// actions with its temporal network (snap_search.h). Scheduling: the plan's order lifted to
// its causal and threat orderings, every happening at its earliest time (temporal_plan.h).
// Improving: action elimination, then snap searches bounded by the best makespan so far,
// each plan they find eliminated and scheduled again, while the budget lasts. Every plan is
// checked against the task (plan_check.h) before it counts.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/limits.h"
#include "planner/search.h"
#include "planner/temporal/temporal_plan.h"
#include "sas/temporal_task.h"

namespace mars::planner::temporal {

struct TemporalConfig {
  double epsilon = kDefaultEpsilon;
  // "auto" (compressed, then compiled, then snap), "compressed" (only the compressed task:
  // plans with no two actions overlapping before scheduling), "compiled" (only the classical
  // search over the snap actions, snap_compilation.h), "snap" (the snap search only).
  std::string strategy = "auto";
  // The classical planner's configuration for the compressed task.
  SearchConfig classical;
  // The first snap search's heuristic: "ff" (FF over snap actions, ties by makespan) or
  // "temporal" (the temporal relaxed plan of earliest achievers, makespan_bound.h).
  std::string snap_heuristic = "ff";
  bool improve = true;
  // The improvement's budget of the thread's CPU time: this, or the larger of 5 s and the
  // CPU time the run has taken so far; with `anytime`, what is left of the time limit.
  std::optional<double> improve_time;
  bool anytime = false;
  // Per operator its agent, or -1 (empty: no agents): with agents, each agent does one
  // action at a time, the agents' actions run side by side.
  std::vector<int> owner;
};

struct TemporalResult {
  SearchStatus status = SearchStatus::Incomplete;
  std::optional<TemporalPlan> plan;
  std::string found_by;
  nlohmann::json phases = nlohmann::json::array();  // each search and improvement
  SearchStatistics statistics;                      // of the snap searches together
  nlohmann::json to_json() const;                   // for plan.json "search"
};

// Throws UsageError for a strategy it does not know or an epsilon <= 0.
TemporalResult solve_temporal(const sas::TemporalTask& task, const TemporalConfig& config,
                              ResourceLimits& limits);

}  // namespace mars::planner::temporal
