// The kernels of a plan (Fikes & Nilsson's triangle tables, the reactive planner's K_i): for
// each step i, the partial state under which steps i+1..n still reach the goal, the goal
// regressed through them. A state that satisfies K_i finishes with the plan's suffix, so a
// shortcut need not come back to the plan's own state, only to a state that fits the rest
// of the plan. With conditional effects the regression stays sound by keeping the values
// the plan had on every variable an effect condition reads.
#pragma once

#include <vector>

#include "planner/plan.h"
#include "sas/task.h"

namespace mars::planner {

struct PlanKernels {
  std::vector<std::vector<sas::Fact>> kernels;  // K_0 .. K_n, each sorted by variable
  std::vector<long long> suffix_cost;           // cost of steps i+1 .. n, for each i
};

// Precondition: `plan` is a plan of `task`.
PlanKernels plan_kernels(const sas::Task& task, const Plan& plan);

inline bool satisfies(const std::vector<int>& state, const std::vector<sas::Fact>& partial) {
  for (const sas::Fact& f : partial)
    if (state[f.var] != f.value) return false;
  return true;
}

}  // namespace mars::planner
