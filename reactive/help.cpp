#include "reactive/help.h"

#include <algorithm>

#include "planner/plan.h"

namespace mars::reactive {

std::vector<HelpNeeded> help_needed(const TransitionSystem& ts, const std::vector<int>& own_ops,
                                    const std::vector<int>& state,
                                    const std::vector<int>& joint_recovery, int resume_step) {
  const sas::Task& task = ts.task;
  std::vector<char> own(task.num_operators(), 0);
  for (int op : own_ops) own[op] = 1;
  // The states along the recovery, to read which conditional effects fire.
  std::vector<std::vector<int>> states{state};
  for (int op : joint_recovery) states.push_back(planner::successor(task, states.back(), op));
  // Regress the kernel through the recovery: `needed` holds the facts still to be made
  // true by an earlier action (or already true in `state`).
  std::vector<int> needed(task.num_variables(), -1);
  for (const sas::Fact& f : ts.kernels[resume_step]) needed[f.var] = f.value;
  std::vector<HelpNeeded> out;
  for (int k = static_cast<int>(joint_recovery.size()) - 1; k >= 0; --k) {
    const int op = joint_recovery[k];
    const sas::Operator& o = task.operators[op];
    for (const sas::Effect& e : o.effects) {
      if (needed[e.var] != e.value || states[k + 1][e.var] != e.value) continue;
      if (states[k][e.var] == e.value) continue;  // held before: not this action's doing
      if (!own[op])
        out.push_back({sas::value_name_to_pddl(task.variables[e.var].values[e.value]),
                       planner::pddl_action(o.name)});
      needed[e.var] = -1;
    }
    for (const sas::Fact& f : o.preconditions) needed[f.var] = f.value;
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace mars::reactive
