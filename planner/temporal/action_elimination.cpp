#include "planner/temporal/action_elimination.h"

#include "planner/temporal/snap_sequence.h"

namespace mars::planner::temporal {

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
      const int op = best.snaps[i];
      if (snaps.kind(op) == SnapKind::End) continue;
      std::vector<int> shorter;
      shorter.reserve(best.snaps.size());
      bool ended = snaps.kind(op) == SnapKind::Instant;
      for (int k = 0; k < static_cast<int>(best.snaps.size()); ++k) {
        if (k == i) continue;
        // The first end after the start is its own (an action never overlaps itself).
        if (!ended && k > i && best.snaps[k] == snaps.action(snaps.action_of(op)).end_operator) {
          ended = true;
          continue;
        }
        shorter.push_back(best.snaps[k]);
      }
      if (!sequence_runs(snaps, shorter, true)) continue;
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
