// Makespan improvement by reordering the happenings of a plan. The schedule follows from
// the order of the happenings (the orderings lifted from it, temporal_plan.h), and lifting
// only drops orderings, it never turns one round: two actions that touch one variable keep
// the order the search gave them, although the other order may be shorter (starting an
// order before shipping another frees no stack sooner, but makes its products sooner). So
// each action is moved to every other place in the sequence, its start and end together
// when nothing happens between them, else each alone, and a move that keeps a plan and
// shortens the makespan is kept (the best one of each action); passes repeat until none is.
#pragma once

#include <vector>

#include "core/limits.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_plan.h"

namespace mars::planner::temporal {

// `plan` reordered (as `plan` when no move shortens it); stops early, keeping the best so
// far, when `limits` says so. `owner` as schedule()'s.
TemporalPlan reorder_actions(const SnapActions& snaps, const TemporalPlan& plan,
                             ResourceLimits& limits, const std::vector<int>* owner = nullptr);

}  // namespace mars::planner::temporal
