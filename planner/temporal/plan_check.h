// Checks a temporal plan against its temporal task before mars writes it: durations within
// their bounds, happenings executed in time order (simultaneous ones together), every
// at-start and at-end condition where it is due, every running action's invariant in every
// state while it runs, no two interfering happenings closer than epsilon, no action ending
// that does not run, none left running, and the goal at the end. The same semantics as
// VAL's on the SAS+ task; the PDDL-level validator (validate/) is the second opinion.
#pragma once

#include <string>

#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_plan.h"

namespace mars::planner::temporal {

struct PlanCheck {
  bool valid = true;
  std::string reason;  // of the first failure
  double time = 0;     // when it happens
};

PlanCheck check_plan(const SnapActions& snaps, const TemporalPlan& plan);

}  // namespace mars::planner::temporal
