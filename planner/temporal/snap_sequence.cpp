#include "planner/temporal/snap_sequence.h"

#include "planner/plan.h"

namespace mars::planner::temporal {

bool sequence_runs(const SnapActions& snaps, const std::vector<int>& sequence, bool to_goal) {
  const sas::Task& task = snaps.task();
  std::vector<int> state = task.initial_state;
  std::vector<char> running(snaps.num_actions(), 0);
  std::vector<int> running_list;
  for (const int op : sequence) {
    if (op < 0 || op >= task.num_operators()) return false;
    const int action = snaps.action_of(op);
    const SnapKind kind = snaps.kind(op);
    if (kind == SnapKind::End && !running[action]) return false;
    if (kind == SnapKind::Start && running[action]) return false;
    if (!is_applicable(task, state, op)) return false;
    state = successor(task, state, op);
    if (kind == SnapKind::Start) {
      running[action] = 1;
      running_list.push_back(action);
    } else if (kind == SnapKind::End) {
      running[action] = 0;
      std::erase(running_list, action);
    }
    for (const int a : running_list)
      if (!snaps.invariant_holds(a, state)) return false;
  }
  if (!to_goal) return true;
  return running_list.empty() && satisfies_goal(task, state);
}

}  // namespace mars::planner::temporal
