// LAMA's restarts after the first plan (Richter & Westphal 2010, as Fast Downward's `lama`
// alias runs them): lazy searches with FF and the landmark sum, each pruning every path
// that costs as much as the best plan so far. On a task with action costs the heuristics
// count each action at its cost plus one and a greedy search comes first; then weighted A*
// with weights 5, 3, 2 and 1 (reopening closed states), the last repeated while it finds
// cheaper plans. A weighted A* that exhausts its bounded space proves the best plan
// optimal, and the restarts stop there; otherwise they run until the time limit.
#pragma once

#include <memory>

#include "core/limits.h"
#include "planner/landmarks.h"
#include "planner/plan_history.h"
#include "planner/plan_improvement.h"
#include "sas/task.h"

namespace mars::planner {

// Starts from `history`'s best plan (there must be one) and records every restart in it.
// `landmarks` are the first search's (unit costs; may be null). With `improve`, the first
// plan and every plan a restart finds are improved (planner/plan_improvement.h) before the
// next restart, whose bound is then the improved cost.
// Returns whether the best plan is proven optimal.
// `one_budget`: `limits` are one improvement's budget (improve_within_budget()): the
// improvements after the first record no budget of their own, and the restarts' phases say
// they ran within it ("in_budget").
bool search_anytime(const sas::Task& task, const std::shared_ptr<const LandmarkCount>& landmarks,
                    const ImproveOptions* improve, ResourceLimits& limits, PlanHistory& history,
                    bool one_budget = false);

// The default's improvement after its search: one budget of CPU time
// (ImproveOptions::budget_s) for improving the plan and, with `options.restarts` and
// `landmarks`, once the neighbourhoods stall, for LAMA's restarts bounded by the best cost,
// each plan they find improved in turn. Returns whether the best plan is proven optimal.
bool improve_within_budget(const sas::Task& task,
                           const std::shared_ptr<const LandmarkCount>& landmarks,
                           const ImproveOptions& options, ResourceLimits& limits,
                           PlanHistory& history);

}  // namespace mars::planner
