#include "reactive/repair/help.h"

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
  // true by an earlier action (or already true in `state`); `for_asker` whether the plan
  // or one of the asking agent's own actions needs it (what another agent needs for its
  // own next action is that agent's business, not a fluent to ask for).
  std::vector<int> needed(task.num_variables(), -1);
  std::vector<char> for_asker(task.num_variables(), 0);
  for (const sas::Fact& f : ts.kernels[resume_step]) {
    needed[f.var] = f.value;
    for_asker[f.var] = 1;
  }
  // Facts the plan itself has another agent achieve are that agent's work, not help.
  std::vector<std::vector<char>> others_job(task.num_variables());
  for (int v = 0; v < task.num_variables(); ++v)
    others_job[v].assign(task.variables[v].domain_size(), 0);
  for (int op : ts.plan.operators)
    if (!own[op])
      for (const sas::Effect& e : task.operators[op].effects) others_job[e.var][e.value] = 1;
  std::vector<HelpNeeded> out;
  for (int k = static_cast<int>(joint_recovery.size()) - 1; k >= 0; --k) {
    const int op = joint_recovery[k];
    const sas::Operator& o = task.operators[op];
    for (const sas::Effect& e : o.effects) {
      if (needed[e.var] != e.value || states[k + 1][e.var] != e.value) continue;
      if (states[k][e.var] == e.value) continue;  // held before: not this action's doing
      // Asked for: made true by another agent, needed by the asker or the plan, and not
      // merely restored (it held when the failure was observed).
      if (!own[op] && for_asker[e.var] && state[e.var] != e.value && !others_job[e.var][e.value])
        out.push_back({sas::value_name_to_pddl(task.variables[e.var].values[e.value]),
                       planner::pddl_action(o.name)});
      needed[e.var] = -1;
    }
    for (const sas::Fact& f : o.preconditions) {
      needed[f.var] = f.value;
      for_asker[f.var] = own[op];
    }
  }
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace mars::reactive
