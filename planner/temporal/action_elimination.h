// Makespan improvement by action elimination: an action (its start and its end) whose
// removal leaves a plan, scheduled no later than before, is dropped; passes repeat until
// none can be (the temporal form of the classical plan improvement's first step, for the
// detours a greedy search leaves in its plans).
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
