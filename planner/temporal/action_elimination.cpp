#include "planner/temporal/action_elimination.h"

#include "planner/plan.h"

namespace mars::planner::temporal {
namespace {

// `sequence` without the happenings of the action started at `first`, and without every
// later action that then no longer runs (a start or an instantaneous action whose conditions
// fail, or that would break a running action's invariant): greedy action elimination, which
// takes a detour out whole (a move and the move back). Empty when what is left is no plan
// (an end that no longer fits, the goal not reached).
std::vector<int> without_action(const SnapActions& snaps, const std::vector<int>& sequence,
                                int first) {
  const sas::Task& task = snaps.task();
  std::vector<char> dropped(snaps.num_actions(), 0);
  std::vector<char> running(snaps.num_actions(), 0);
  std::vector<int> running_list;
  std::vector<int> state = task.initial_state;
  std::vector<int> kept;
  std::vector<int> next;
  for (int k = 0; k < static_cast<int>(sequence.size()); ++k) {
    const int op = sequence[k];
    const int action = snaps.action_of(op);
    const SnapKind kind = snaps.kind(op);
    if (kind == SnapKind::End) {
      if (!running[action]) {
        if (dropped[action]) continue;
        return {};
      }
    } else if (k == first) {
      if (action >= 0) dropped[action] = 1;
      continue;
    } else if (action >= 0 && dropped[action]) {
      dropped[action] = 0;  // a later start of a dropped action stands on its own
    }
    bool fits = is_applicable(task, state, op);
    if (fits) {
      next = successor(task, state, op);
      for (const int a : running_list)
        if ((kind != SnapKind::End || a != action) && !snaps.invariant_holds(a, next)) fits = false;
      if (kind == SnapKind::Start && !snaps.invariant_holds(action, next)) fits = false;
    }
    if (!fits) {
      if (kind == SnapKind::End) return {};
      if (action >= 0) dropped[action] = 1;
      continue;
    }
    state.swap(next);
    kept.push_back(op);
    if (kind == SnapKind::Start) {
      running[action] = 1;
      running_list.push_back(action);
    } else if (kind == SnapKind::End) {
      running[action] = 0;
      std::erase(running_list, action);
    }
  }
  if (!running_list.empty() || !satisfies_goal(task, state)) return {};
  return kept;
}

}  // namespace

TemporalPlan eliminate_actions(const SnapActions& snaps, const TemporalPlan& plan,
                               ResourceLimits& limits, const std::vector<int>* owner) {
  TemporalPlan best = plan;
  const double round_to = time_resolution(plan.epsilon);
  bool changed = true;
  while (changed) {
    changed = false;
    // The latest actions first: they are the ones most often left over.
    for (int i = static_cast<int>(best.snaps.size()) - 1; i >= 0; --i) {
      if (i >= static_cast<int>(best.snaps.size())) continue;
      if (limits.check() != LimitHit::None) return best;
      if (snaps.kind(best.snaps[i]) == SnapKind::End) continue;
      const std::vector<int> shorter = without_action(snaps, best.snaps, i);
      if (shorter.empty()) continue;
      std::optional<TemporalPlan> scheduled =
          schedule(snaps, shorter, plan.epsilon, round_to, owner);
      if (!scheduled || scheduled->makespan > best.makespan + 1e-9) continue;
      best = std::move(*scheduled);
      changed = true;
    }
  }
  return best;
}

}  // namespace mars::planner::temporal
