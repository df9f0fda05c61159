// A temporal task (PDDL 2.1 level 3, durative actions) on top of the SAS+ task: each durative
// action is two snap operators of `task` (its start and its end), with its over-all
// conditions as an invariant that must hold from just after the start until the end, and
// its duration as a constraint between the two. Classical tasks never build one; a
// TemporalTask with no durative actions is a classical task with a makespan metric.
//
// This header is the contract between translation (sas/temporal_translate.h, which makes
// it), the temporal planner (planner/temporal/), `mars translate` and the reactive side.
#pragma once

#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::sas {

struct DurativeAction {
  std::string name;  // "navigate rover0 waypoint1 waypoint2" (FD style, as Operator::name)
  // Indices into TemporalTask::task.operators. The start operator's preconditions are the
  // at-start conditions and its effects the at-start effects; the end operator's are the
  // at-end ones. Their names are `name` followed by " [start]" and " [end]".
  int start_operator = -1;
  int end_operator = -1;
  std::vector<Fact> over_all;  // sorted by var, at most one per var
  // The duration, evaluated from the static functions of the problem: `(= ?duration E)`
  // gives min_duration == max_duration. Both are >= 0.
  double min_duration = 0;
  double max_duration = 0;
};

struct TemporalTask {
  // Variables, mutex groups, initial state, goal and every operator: the snap operators of
  // the durative actions and the instantaneous (non-durative) actions, if any. An operator
  // that no durative action names is instantaneous.
  Task task;
  std::vector<DurativeAction> actions;
  // `:metric minimize (total-time)`, or no metric (makespan is what temporal planners
  // minimise then too). False only for a metric mars does not optimise (it says so).
  bool minimize_makespan = true;
};

}  // namespace mars::sas
