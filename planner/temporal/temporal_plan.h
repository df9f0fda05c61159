// A temporal plan: each step a durative action (or an instantaneous one) with its start
// time and duration, sorted by start, and the snap sequence it was scheduled from. Made
// from a sequence of happenings by scheduling every one at its earliest time in the simple
// temporal network of its causal and threat orderings (so independent actions overlap).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "planner/temporal/snap_actions.h"

namespace mars::planner::temporal {

inline constexpr double kDefaultEpsilon = 0.001;

struct TemporalStep {
  int action = -1;  // durative action index, or -1 for an instantaneous operator
  int op = -1;      // the action's start operator, or the instantaneous operator
  double start = 0;
  double duration = 0;  // 0 for an instantaneous operator
  double end() const { return start + duration; }
};

struct TemporalPlan {
  std::vector<TemporalStep> steps;  // sorted by start (ties: as the snap sequence had them)
  double makespan = 0;
  double epsilon = kDefaultEpsilon;
  std::vector<int> snaps;  // the sequence of happenings it was scheduled from, if known
  int num_actions() const { return static_cast<int>(steps.size()); }
};

// Schedules `snaps` (a sequence of happenings in which every start is ended) at their
// earliest times; nullopt when its orderings and durations are inconsistent, or an end has
// no running start. Times are rounded to multiples of `round_to` (0: not rounded), which
// keeps the separations whole when they are written with that many decimals. With `owner`
// (per operator: its agent or -1), each agent's actions follow one another.
std::optional<TemporalPlan> schedule(const SnapActions& snaps, const std::vector<int>& sequence,
                                     double epsilon, double round_to,
                                     const std::vector<int>* owner = nullptr);

// `t` rounded to a multiple of `round_to` (0: as it is).
double round_time(double t, double round_to);

// The precision times are written with: 0.001 (three decimals), or finer for a finer
// epsilon.
double time_resolution(double epsilon);

// The sequence of happenings of `plan` in time order (starts and ends; ties in the order
// of the steps, ends before starts).
std::vector<int> happenings_in_time_order(const SnapActions& snaps, const TemporalPlan& plan);

}  // namespace mars::planner::temporal
