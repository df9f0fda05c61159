#include "planner/plan_improvement.h"

#include <algorithm>
#include <new>

#include "core/error.h"
#include "core/progress.h"
#include "planner/action_elimination.h"
#include "planner/plan_neighbourhood.h"
#include "planner/sub_limits.h"

namespace mars::planner {

double ImproveOptions::budget_s(const ResourceLimits& limits) const {
  if (time_s) return *time_s;
  return std::max(min_time_s, time_fraction * limits.thread_cpu_used());
}

ImproveOutcome improve_plan(const sas::Task& task, const ImproveOptions& options,
                            ResourceLimits& limits, PlanHistory& history) {
  if (!history.best) throw InternalError("improve_plan: no plan to improve");
  double budget = options.budget_s(limits);
  if (const auto left = limits.thread_cpu_left()) budget = std::min(budget, *left);
  ResourceLimits own = limits_within(limits, options.wall_time_s, budget);
  ImproveOutcome outcome;
  long long size = options.first_expansions;
  bool eliminate = true;
  int fruitless = 0;
  bool first_phase = true;
  try {
    PlanNeighbourhoodSearch neighbourhood(task, options.rejoin_kernels);
    while (true) {
      if (eliminate) {
        // The first phase of an improvement says its budget (bench/plan.py checks it is kept).
        PlanPhase done("action-elimination");
        if (first_phase && options.record_budget) done.budget_s = budget;
        history.record(std::move(done), eliminate_actions(task, *history.best, own));
        eliminate = false;
        first_phase = false;
      }
      if (own.check_now() != LimitHit::None) {
        outcome.stopped = true;
        break;
      }
      if (options.max_expansions && size > *options.max_expansions) break;
      const long long before = history.best->cost;
      neighbourhood.centre(*history.best, size);
      const SearchResult result = neighbourhood.run(own);
      if (result.status != SearchStatus::Solved) {
        outcome.stopped = true;
        break;
      }
      PlanPhase done("plan-neighbourhood");
      done.neighbourhood = size;
      done.graph_states = neighbourhood.graph_states();
      done.expanded = neighbourhood.expanded();
      history.record(std::move(done), result.plan);
      if (neighbourhood.exhausted()) {
        outcome.optimal = true;
        progress("plan neighbourhood: the whole state space, the plan (cost {}) is optimal",
                 history.best->cost);
        break;
      }
      if (history.best->cost < before) {
        eliminate = true;  // the same size again around the new plan, after elimination
        fruitless = 0;
      } else {
        if (options.patience && ++fruitless >= *options.patience) break;
        size *= 2;
      }
    }
  } catch (const std::bad_alloc&) {
    outcome.stopped = true;  // the graph is gone with the exception; the best plan stays
  }
  return outcome;
}

}  // namespace mars::planner
