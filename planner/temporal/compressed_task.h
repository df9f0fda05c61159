// A temporal task compressed into a classical one: each durative action becomes one
// operator that is its start followed at once by its end (its at-end conditions and its
// invariant regressed through the start's effects, its effects the start's overridden by
// the end's), instantaneous operators stay. A plan of the compressed task, its actions
// expanded back into their snaps, is a sequence of happenings in which no two actions
// overlap: valid as it stands, and the scheduler lifts the overlap back in. The classical
// planner's search (planner/search.h) is much stronger than the snap search where no
// action has to run while another runs; where one must (required concurrency), the
// compressed task has no plan and the snap search takes over (temporal_solve.h).
#pragma once

#include <vector>

#include "planner/temporal/snap_actions.h"
#include "sas/task.h"

namespace mars::planner::temporal {

struct CompressedTask {
  sas::Task task;  // costs: durations rounded up to whole units (at least 1), use_metric
  // Per operator of `task`: the durative action it compresses, or -1 ...
  std::vector<int> action;
  // ... and then the instantaneous operator of the temporal task it is.
  std::vector<int> instant;
  int dropped = 0;  // durative actions that cannot be compressed (left out)
};

CompressedTask compress(const SnapActions& snaps);

// The happenings of a compressed plan: start and end of each action, one after the other.
std::vector<int> expand_compressed(const CompressedTask& compressed, const SnapActions& snaps,
                                   const std::vector<int>& operators);

}  // namespace mars::planner::temporal
