// Makespan improvement by greedy action elimination (the temporal form of the classical
// plan improvement's first step, for the detours a greedy search leaves in its plans): an
// action is dropped with every later action that no longer runs without it (a move and the
// move back go together), and the rest is kept when it is still a plan, scheduled no later
// than before; passes repeat until nothing can be dropped.
#pragma once

#include <vector>

#include "core/limits.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_plan.h"

namespace mars::planner::temporal {

// `plan` with every droppable action dropped (as `plan` itself when none is); stops early,
// keeping what it has, when `limits` says so. `plan.snaps` must be its sequence.
// `owner` as schedule()'s.
TemporalPlan eliminate_actions(const SnapActions& snaps, const TemporalPlan& plan,
                               ResourceLimits& limits, const std::vector<int>* owner = nullptr);

}  // namespace mars::planner::temporal
