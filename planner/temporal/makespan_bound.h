// A lower bound on the makespan of every plan that extends a partial plan: h^max in time
// over the snap actions, with deletes and resource conflicts relaxed away. Each fact of
// the state is available from the time the happening that set it is scheduled at; a start
// happens once its conditions are available, an end no earlier than its start plus the
// minimum duration and once its conditions and its action's invariant are available; a
// running action's end counts from its real start. The goal and the end of every running
// action must be reached, and no plan can do that sooner than the relaxation does.
//
// The bounded searches of the makespan improvement prune with it: a partial plan whose
// bound reaches the best makespan so far cannot lead to a shorter plan.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "planner/temporal/snap_actions.h"

namespace mars::planner::temporal {

class MakespanBound {
 public:
  static constexpr double kUnreachable = std::numeric_limits<double>::infinity();

  explicit MakespanBound(const SnapActions& snaps);
  // `available[var]`: when the variable took its value in `state`; `running`: each running
  // action with its start time. kUnreachable when the goal or a running action's end is.
  double evaluate(const std::vector<int>& state, const std::vector<double>& available,
                  const std::vector<std::pair<int, double>>& running);
  // After evaluate() (not kUnreachable): the relaxed plan of the earliest achievers, back
  // from the goal and the running actions' ends, as POPF's temporal relaxed plan: its
  // number of happenings (the heuristic of the bounded searches, which then prefers an idle
  // agent to a busy one), and in `preferred` those of them applicable now.
  int relaxed_plan(std::vector<int>& preferred);

 private:
  struct Edge {
    int op;
    double delay;  // added to the fact's time for this operator (a start to its end: the duration)
  };
  int prop(int var, int value) const { return offsets_[var] + value; }

  const SnapActions& snaps_;
  std::vector<int> offsets_;
  int num_facts_ = 0;  // facts of the variables; then one "started" fact per action
  std::vector<std::vector<Edge>> precondition_of_;
  std::vector<int> num_preconditions_;
  std::vector<std::vector<int>> adds_;  // per operator: the facts it makes available
  std::vector<int> goals_;
  std::vector<std::vector<int>> pre_props_;  // per operator (an end: with "started")
  // per evaluation
  std::vector<double> time_;
  std::vector<int> unsatisfied_;
  std::vector<double> ready_;
  std::vector<int> achiever_;  // per fact: the operator that reached it first, -1: the state
  std::vector<int> running_ends_;
  std::vector<char> marked_, op_marked_;
  std::vector<int> stack_, marked_ops_;
};

}  // namespace mars::planner::temporal
