#include "planner/anytime_search.h"

#include <algorithm>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "planner/lazy_search.h"
#include "planner/sub_limits.h"

namespace mars::planner {

namespace {

struct Restart {
  int weight = 0;  // 0: greedy
  bool reopen_closed = false;
};

// Between restarts improvement gets a quarter of the time left (the restarts, the rest),
// of CPU time and of wall-clock time, unless it was given a budget of its own.
ImproveOptions between_restarts(const ImproveOptions& options, const ResourceLimits& limits) {
  ImproveOptions out = options;
  if (!out.time_s) {
    if (const auto limit = limits.time_limit_seconds()) {
      out.time_s = std::max(options.min_time_s, 0.25 * (*limit - limits.elapsed_seconds()));
      out.wall_time_s = out.time_s;
    }
  }
  return out;
}

bool unit_cost(const sas::Task& task) {
  return std::all_of(task.operators.begin(), task.operators.end(),
                     [](const sas::Operator& op) { return op.cost == 1; });
}

}  // namespace

bool search_anytime(const sas::Task& task, const std::shared_ptr<const LandmarkCount>& landmarks,
                    const ImproveOptions* improve, ResourceLimits& limits, PlanHistory& history,
                    bool one_budget) {
  if (!history.best) throw InternalError("search_anytime: no first plan");
  const bool unit = unit_cost(task);
  // The heuristics see costs plus one on tasks with action costs (zero-cost actions would
  // look free); g is always the real cost.
  const CostType heuristic_costs = unit ? CostType::Normal : CostType::PlusOne;
  std::vector<Restart> restarts;
  if (!unit) restarts.push_back({0, false});
  for (int w : {5, 3, 2, 1}) restarts.push_back({w, true});

  // The first plan is improved too: a cheaper bound prunes more in every restart.
  if (improve && improve_plan(task, between_restarts(*improve, limits), limits, history).optimal)
    return true;
  ImproveOptions later;
  if (improve) {
    later = *improve;
    if (one_budget) later.record_budget = false;
  }
  bool proven = false;
  // A budget the improvement used up leaves nothing for a restart.
  if (limits.check_now() != LimitHit::None) return false;
  std::shared_ptr<const LandmarkCount> counts = landmarks;
  if (landmarks && !unit)
    counts = std::make_shared<LandmarkCount>(task, landmarks->graph(), heuristic_costs);
  for (std::size_t i = 0; history.best->cost > 0; ++i) {
    const Restart& restart = restarts[std::min(i, restarts.size() - 1)];
    LazyOptions options;
    options.weight = restart.weight;
    options.reopen_closed = restart.reopen_closed;
    options.bound = history.best->cost;
    const std::string phase = restart.weight == 0 ? "lazy-greedy" : "lazy-wastar";
    progress("restart: {} (weight {}), plans cheaper than {}", phase, restart.weight,
             options.bound);
    SearchResult result;
    {
      LazySearch search(task, make_heuristic("ff", task, heuristic_costs), counts, CostType::Normal,
                        options);
      result = search.run(limits);
    }
    const bool stopped =
        result.status == SearchStatus::OutOfTime || result.status == SearchStatus::OutOfMemory;
    PlanPhase done(phase);
    done.weight = restart.weight;
    done.bound = options.bound;
    done.expanded = result.statistics.expanded;
    if (stopped) done.stopped_by = result.status == SearchStatus::OutOfTime ? "time" : "memory";
    done.in_budget = one_budget;
    history.record(std::move(done), result.plan);
    if (stopped) break;
    if (result.status != SearchStatus::Solved) {
      // Weighted A* reopens closed states: it met every state cheaper than the bound.
      if (restart.reopen_closed) {
        proven = true;
        progress("no plan cheaper than {}: the plan is optimal", options.bound);
        break;
      }
      continue;
    }
    if (improve && improve_plan(task, between_restarts(later, limits), limits, history).optimal) {
      proven = true;
      break;
    }
    if (limits.check_now() != LimitHit::None) break;
  }
  return proven;
}

bool improve_within_budget(const sas::Task& task,
                           const std::shared_ptr<const LandmarkCount>& landmarks,
                           const ImproveOptions& options, ResourceLimits& limits,
                           PlanHistory& history) {
  if (!options.restarts || !landmarks) return improve_plan(task, options, limits, history).optimal;
  ResourceLimits budget = limits_within(limits, std::nullopt, options.budget_s(limits));
  ImproveOptions inner = options;
  inner.time_s = budget.thread_cpu_left();  // all of it: the patience ends it sooner
  return search_anytime(task, landmarks, &inner, budget, history, true);
}

}  // namespace mars::planner
