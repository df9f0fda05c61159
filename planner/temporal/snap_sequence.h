// Running a sequence of happenings on the temporal task in its own order, as the search
// does: each happening applicable where it stands, ends only of running actions, no action
// overlapping itself, every running action's invariant intact after every happening, and
// (for a plan) the goal reached with nothing left running.
#pragma once

#include <vector>

#include "planner/temporal/snap_actions.h"

namespace mars::planner::temporal {

// Whether `sequence` runs from the initial state; with `to_goal`, also whether it ends in a
// goal state with no action running.
bool sequence_runs(const SnapActions& snaps, const std::vector<int>& sequence, bool to_goal);

}  // namespace mars::planner::temporal
