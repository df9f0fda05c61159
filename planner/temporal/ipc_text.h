// A temporal plan in the IPC temporal format that VAL reads: one line per action,
// "0.000: (navigate r w1 w2) [5.000]", times with three decimals (more when epsilon is
// finer than 0.001), an instantaneous action without a duration, then "; makespan = M".
#pragma once

#include <string>

#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_plan.h"

namespace mars::planner::temporal {

std::string temporal_plan_to_ipc(const SnapActions& snaps, const TemporalPlan& plan);
// The name of a step as PDDL: "(navigate r w1 w2)".
std::string step_action(const SnapActions& snaps, const TemporalStep& step);
// A time as written: rounded to the plan's resolution (temporal_plan.h, time_resolution).
double written_time(double time, double epsilon);

}  // namespace mars::planner::temporal
