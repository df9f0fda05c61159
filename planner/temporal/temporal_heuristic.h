// The temporal relaxed-plan heuristic: FF's relaxed plan over the snap actions, with each
// end reachable once its start is (a fact "started" per action, true for the actions that
// run) and requiring its action's invariant, and with the end of every running action part
// of the goal (a plan is done only when nothing runs), as CRIKEY and POPF relax time.
//
// Why FF over snap actions and not a relaxation that adds up durations: the search needs
// to know how far the goal is in happenings, which is what guides it to a plan at all; the
// makespan is the scheduler's and the improvement's to shorten (temporal_solve.h). The
// relaxed plan's applicable happenings are the preferred ones, as FF's helpful actions.
#pragma once

#include <memory>
#include <vector>

#include "planner/relaxation.h"
#include "planner/temporal/snap_actions.h"
#include "sas/task.h"

namespace mars::planner::temporal {

class TemporalHeuristic {
 public:
  static constexpr int kDeadEnd = Heuristic::kDeadEnd;

  explicit TemporalHeuristic(const SnapActions& snaps);
  // h of `state` with `running` (the actions that run, any order); kDeadEnd when even the
  // relaxation cannot reach the goal and end every running action.
  int evaluate(const std::vector<int>& state, const std::vector<int>& running);
  // The operators of the last relaxed plan that are applicable now.
  const std::vector<int>& preferred() const { return ff_->preferred_operators(); }

 private:
  const SnapActions& snaps_;
  sas::Task relaxed_;  // the snap task with "started" and "ended" facts per action
  std::unique_ptr<RelaxationHeuristic> ff_;
  std::vector<int> values_;
};

}  // namespace mars::planner::temporal
