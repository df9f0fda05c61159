// The snap actions of a temporal task as a classical task, durations left out: a variable
// per durative action says whether it runs; a start needs it idle and makes it run, an end
// needs it running (with its at-end conditions and its invariant) and makes it idle; a
// happening that would break the invariant of an action needs that action idle; the goal
// wants every action idle. Any plan of it is a sequence of happenings that the snap search
// could have found; only its durations are unchecked, so the scheduler either makes it a
// temporal plan or refuses it. The classical planner's search is much the stronger one,
// and most required concurrency (a door held open by a turned knob) fits the durations.
#pragma once

#include <vector>

#include "planner/temporal/snap_actions.h"
#include "sas/task.h"

namespace mars::planner::temporal {

struct SnapCompilation {
  sas::Task task;            // costs: a start its duration rounded up (at least 1), others 1
  std::vector<int> snap_op;  // per operator of `task`: the temporal task's operator
};

SnapCompilation compile_snaps(const SnapActions& snaps);

}  // namespace mars::planner::temporal
