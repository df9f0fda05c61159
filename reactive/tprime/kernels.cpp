#include "reactive/tprime/kernels.h"

#include <map>

namespace mars::reactive {
namespace {

bool holds(const std::vector<int>& state, const std::vector<sas::Fact>& facts) {
  for (const sas::Fact& fact : facts)
    if (state[fact.var] != fact.value) return false;
  return true;
}

}  // namespace

std::vector<PartialState> compute_kernels(const sas::Task& task,
                                          const std::vector<int>& plan_operators,
                                          const std::vector<std::vector<int>>& plan_states) {
  const std::size_t n = plan_operators.size();
  std::vector<PartialState> kernels(n + 1);
  kernels[n] = task.goal;
  for (std::size_t i = n; i-- > 0;) {
    const sas::Operator& op = task.operators[plan_operators[i]];
    const std::vector<int>& before = plan_states[i];
    // Every fact added below holds in s_i, so the map never sees two values for a variable.
    std::map<int, int> regressed;
    for (const sas::Fact& pre : op.preconditions) regressed[pre.var] = pre.value;
    for (const sas::Fact& needed : kernels[i + 1]) {
      bool achieved = false;
      for (const sas::Effect& effect : op.effects) {
        if (effect.var != needed.var) continue;
        // Fix the condition to s_i: then the effect fires (or not) as it did in s_i.
        for (const sas::Fact& cond : effect.conditions) regressed[cond.var] = before[cond.var];
        if (holds(before, effect.conditions)) achieved = true;
      }
      if (!achieved) regressed[needed.var] = needed.value;
    }
    for (const auto& [var, value] : regressed) kernels[i].push_back({var, value});
  }
  return kernels;
}

}  // namespace mars::reactive
