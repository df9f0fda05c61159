#include "reactive/execution/monitor.h"

#include "planner/plan.h"

namespace mars::reactive {

std::optional<std::string> Monitor::before(const QueuedAction& item, long long& cost) {
  AgentPlan& plan = *party_.plan;
  const Observation now = plan.sense(party_.world);
  const auto op = plan.operator_of(item.action);
  const bool holds = !now.outside() && op && planner::is_applicable(plan.task(), now.state, *op) &&
                     !disabled_operators(plan.task(), now)[*op];
  if (!holds)
    return now.outside() ? "the world left the task: " + now.inexpressible[0]
                         : "a monitor parameter does not hold before " + item.action;
  running_ = item;
  before_ = now.state;
  cost = plan.task().operators[*op].cost;
  return std::nullopt;
}

Monitor::After Monitor::after() {
  AgentPlan& plan = *party_.plan;
  After out{*running_, false, std::nullopt};
  running_.reset();
  const Observation now = plan.sense(party_.world);
  const int op = *plan.operator_of(out.item.action);
  out.no_effect = !now.outside() && now.state == before_ &&
                  planner::successor(plan.task(), before_, op) != before_;
  // An action that did nothing is tried once more before it is gone around.
  if (out.no_effect && out.item.plan_index >= 0 && ++no_effect_count_[out.item.plan_index] >= 2)
    out.failed_step = out.item.plan_index + 1;
  return out;
}

}  // namespace mars::reactive
