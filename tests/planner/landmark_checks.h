// Checks of a landmark graph and the landmark sum against a plan that is known to be valid.
#pragma once

#include <vector>

#include "planner/landmarks.h"
#include "sas/task.h"

namespace mars::planner::test {

// Every landmark holds somewhere on the plan; natural orderings A -> B have A first
// holding before B does, greedy-necessary ones have A holding right before B first holds;
// the landmark sum never calls a state on the plan a dead end. (Catch2 assertions.)
void check_landmarks_on_plan(const sas::Task& task, const LandmarkCount& count,
                             const std::vector<int>& plan);

}  // namespace mars::planner::test
