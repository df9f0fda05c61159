#include "reactive/tprime/kernels.h"

#include <map>
#include <span>

#include "reactive/tprime/task_view.h"

namespace mars::reactive {
namespace {

bool holds(const std::vector<int>& state, std::span<const sas::Fact> facts) {
  for (const sas::Fact& fact : facts)
    if (state[fact.var] != fact.value) return false;
  return true;
}

// The regression, over a task read through `preconditions(op)`, `effects(op)` and
// `conditions(effect)` (a sas::Task's or a TaskView's).
template <typename Pre, typename Effects, typename Conditions>
std::vector<PartialState> regress(std::span<const sas::Fact> goal, Pre&& preconditions,
                                  Effects&& effects, Conditions&& conditions,
                                  const std::vector<int>& plan_operators,
                                  const std::vector<std::vector<int>>& plan_states) {
  const std::size_t n = plan_operators.size();
  std::vector<PartialState> kernels(n + 1);
  kernels[n].assign(goal.begin(), goal.end());
  for (std::size_t i = n; i-- > 0;) {
    const int op = plan_operators[i];
    const std::vector<int>& before = plan_states[i];
    // Every fact added below holds in s_i, so the map never sees two values for a variable.
    std::map<int, int> regressed;
    for (const sas::Fact& pre : preconditions(op)) regressed[pre.var] = pre.value;
    for (const sas::Fact& needed : kernels[i + 1]) {
      bool achieved = false;
      for (const auto& effect : effects(op)) {
        if (effect.var != needed.var) continue;
        // Fix the condition to s_i: then the effect fires (or not) as it did in s_i.
        const std::span<const sas::Fact> cond = conditions(effect);
        for (const sas::Fact& c : cond) regressed[c.var] = before[c.var];
        if (holds(before, cond)) achieved = true;
      }
      if (!achieved) regressed[needed.var] = needed.value;
    }
    for (const auto& [var, value] : regressed) kernels[i].push_back({var, value});
  }
  return kernels;
}

}  // namespace

std::vector<PartialState> compute_kernels(const sas::Task& task,
                                          const std::vector<int>& plan_operators,
                                          const std::vector<std::vector<int>>& plan_states) {
  return regress(
      task.goal,
      [&](int op) { return std::span<const sas::Fact>(task.operators[op].preconditions); },
      [&](int op) { return std::span<const sas::Effect>(task.operators[op].effects); },
      [](const sas::Effect& e) { return std::span<const sas::Fact>(e.conditions); }, plan_operators,
      plan_states);
}

std::vector<PartialState> compute_kernels(const TaskView& task,
                                          const std::vector<int>& plan_operators,
                                          const std::vector<std::vector<int>>& plan_states) {
  return regress(
      task.goal(), [&](int op) { return task.preconditions(op); },
      [&](int op) { return task.effects(op); },
      [&](const EffectRecord& e) { return task.conditions(e); }, plan_operators, plan_states);
}

}  // namespace mars::reactive
