// Kernels: K_i is the goal regressed through the plan suffix a_{i+1} .. a_n, the partial
// state under which the rest of the plan still reaches the goal. A state is "back on the
// plan at step i" when it satisfies K_i; exact matching against s_i is the paper's mode.
#pragma once

#include <span>
#include <vector>

#include "sas/task.h"

namespace mars::reactive {

class TaskView;  // reactive/tprime/task_view.h

// A partial state: facts sorted by variable, at most one per variable.
using PartialState = std::vector<sas::Fact>;

// K_0 .. K_n for the plan whose states are `plan_states` (s_0 .. s_n). Conditional effects
// are handled soundly: for an effect on a variable the regression needs, the effect's
// condition variables are fixed to their values in s_i, so any state satisfying K_i fires
// exactly the effects s_i fires on those variables.
std::vector<PartialState> compute_kernels(const sas::Task& task,
                                          const std::vector<int>& plan_operators,
                                          const std::vector<std::vector<int>>& plan_states);
// The same over a task read in place (a mapped T''s), building nothing per operator.
std::vector<PartialState> compute_kernels(const TaskView& task,
                                          const std::vector<int>& plan_operators,
                                          const std::vector<std::vector<int>>& plan_states);

inline bool satisfies(std::span<const int> state, const PartialState& partial) {
  for (const sas::Fact& fact : partial)
    if (state[fact.var] != fact.value) return false;
  return true;
}

}  // namespace mars::reactive
