#include "planner/temporal/temporal_heuristic.h"

#include <algorithm>

namespace mars::planner::temporal {
namespace {

// Variables added per action: "started" (1 while it runs) and "ended" (0 while it runs and
// its end is still due, 1 otherwise).
sas::Task relaxed_snap_task(const SnapActions& snaps) {
  sas::Task relaxed = snaps.task();
  const int base = relaxed.num_variables();
  const int n = snaps.num_actions();
  for (int a = 0; a < n; ++a) relaxed.variables.push_back({"started", -1, {"idle", "started"}});
  for (int a = 0; a < n; ++a) relaxed.variables.push_back({"ended", -1, {"due", "ended"}});
  relaxed.initial_state.resize(base + 2 * n, 0);
  for (int a = 0; a < n; ++a) relaxed.initial_state[base + n + a] = 1;
  for (int a = 0; a < n; ++a) {
    const sas::DurativeAction& action = snaps.action(a);
    sas::Operator& start = relaxed.operators[action.start_operator];
    start.effects.push_back({{}, base + a, 1});
    sas::Operator& end = relaxed.operators[action.end_operator];
    // The invariant holds until the end; a fact it contradicts leaves two values of one
    // variable, which the relaxation reads as "never applicable".
    end.preconditions.insert(end.preconditions.end(), action.over_all.begin(),
                             action.over_all.end());
    end.preconditions.push_back({base + a, 1});
    std::sort(end.preconditions.begin(), end.preconditions.end());
    end.preconditions.erase(std::unique(end.preconditions.begin(), end.preconditions.end()),
                            end.preconditions.end());
    end.effects.push_back({{}, base + n + a, 1});
  }
  for (int a = 0; a < n; ++a) relaxed.goal.push_back({base + n + a, 1});
  return relaxed;
}

}  // namespace

TemporalHeuristic::TemporalHeuristic(const SnapActions& snaps)
    : snaps_(snaps), relaxed_(relaxed_snap_task(snaps)) {
  ff_ = std::make_unique<RelaxationHeuristic>(relaxed_, CostType::One, RelaxedCombine::FF);
  values_ = relaxed_.initial_state;
}

int TemporalHeuristic::evaluate(const std::vector<int>& state, const std::vector<int>& running) {
  const int base = snaps_.task().num_variables();
  const int n = snaps_.num_actions();
  std::copy(state.begin(), state.end(), values_.begin());
  for (const int a : running) {
    values_[base + a] = 1;
    values_[base + n + a] = 0;
  }
  const int h = ff_->evaluate(values_);
  for (const int a : running) {
    values_[base + a] = 0;
    values_[base + n + a] = 1;
  }
  return h;
}

}  // namespace mars::planner::temporal
