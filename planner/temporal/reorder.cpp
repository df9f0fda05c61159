#include "planner/temporal/reorder.h"

#include "planner/temporal/snap_sequence.h"

namespace mars::planner::temporal {

TemporalPlan reorder_actions(const SnapActions& snaps, const TemporalPlan& plan,
                             ResourceLimits& limits, const std::vector<int>* owner) {
  TemporalPlan best = plan;
  const double round_to = time_resolution(plan.epsilon);
  std::vector<int> base, candidate;
  bool improved = true;
  while (improved) {
    improved = false;
    for (int i = 0; i < static_cast<int>(best.snaps.size()); ++i) {
      const std::vector<int>& seq = best.snaps;
      const int op = seq[i];
      // The block to move: a start with its end right after it, or one happening.
      int length = 1;
      if (snaps.kind(op) == SnapKind::Start && i + 1 < static_cast<int>(seq.size()) &&
          seq[i + 1] == snaps.action(snaps.action_of(op)).end_operator)
        length = 2;
      base.assign(seq.begin(), seq.begin() + i);
      base.insert(base.end(), seq.begin() + i + length, seq.end());
      std::optional<TemporalPlan> best_move;
      for (int at = 0; at <= static_cast<int>(base.size()); ++at) {
        if (at == i) continue;  // where it was
        if (limits.check() != LimitHit::None) return best;
        candidate.assign(base.begin(), base.begin() + at);
        candidate.insert(candidate.end(), seq.begin() + i, seq.begin() + i + length);
        candidate.insert(candidate.end(), base.begin() + at, base.end());
        if (!sequence_runs(snaps, candidate, true)) continue;
        std::optional<TemporalPlan> moved =
            schedule(snaps, candidate, plan.epsilon, round_to, owner);
        const double to_beat = best_move ? best_move->makespan : best.makespan;
        if (moved && moved->makespan < to_beat - 1e-9) best_move = std::move(moved);
      }
      if (best_move) {
        best = std::move(*best_move);
        improved = true;
      }
    }
  }
  return best;
}

}  // namespace mars::planner::temporal
