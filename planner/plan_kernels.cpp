#include "planner/plan_kernels.h"

namespace mars::planner {

PlanKernels plan_kernels(const sas::Task& task, const Plan& plan) {
  const auto states = execute(task, task.initial_state, plan.operators);
  const std::size_t n = plan.operators.size();
  PlanKernels out;
  out.kernels.resize(n + 1);
  out.suffix_cost.assign(n + 1, 0);
  std::vector<int> needed(task.variables.size(), -1);  // -1: any value
  for (const sas::Fact& g : task.goal) needed[g.var] = g.value;
  auto store = [&](std::size_t i) {
    for (int v = 0; v < static_cast<int>(needed.size()); ++v)
      if (needed[v] >= 0) out.kernels[i].push_back({v, needed[v]});
  };
  store(n);
  for (std::size_t i = n; i-- > 0;) {
    const sas::Operator& op = task.operators[plan.operators[i]];
    const std::vector<int>& before = states[i];
    out.suffix_cost[i] = out.suffix_cost[i + 1] + op.cost;
    // What the step makes true is not needed before it: an effect that fires in the plan's
    // state fires in every state of the kernel (its conditions are kept below).
    for (const sas::Effect& e : op.effects)
      if (satisfies(before, e.conditions)) needed[e.var] = -1;
    for (const sas::Effect& e : op.effects)
      for (const sas::Fact& c : e.conditions) needed[c.var] = before[c.var];
    for (const sas::Fact& pre : op.preconditions) needed[pre.var] = pre.value;
    store(i);
  }
  return out;
}

}  // namespace mars::planner
