// Small SAS+ tasks built in code, so the planner is tested without the translator: a grid
// with a key and a door, a tiny logistics, a task with conditional effects and action
// costs, and an unsolvable one.
#pragma once

#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::planner::test {

// n x n grid, robot from (0,0) to (n-1,n-1); a wall column at x = n/2 with one door in
// it that opens only after picking up a key placed at (0, n-1). Unit costs.
sas::Task grid_task(int n);
// `cities` cities with 2 locations each, one truck per city, one airplane visiting the
// airports (location 0), `packages` packages moved from city i to city i+1. Driving costs
// 2, flying 5, loading/unloading 1 (use_metric).
sas::Task logistics_task(int cities, int packages);
// `lights` lights toggled by one operator with conditional effects (each light flips
// only when its mode switch is on); goal: all lights on.
sas::Task conditional_task(int lights);
// Two rooms, the goal room unreachable.
sas::Task unsolvable_task();

}  // namespace mars::planner::test
