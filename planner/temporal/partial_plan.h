// A partial plan as the temporal search grows it: a sequence of happenings (snap actions and
// instantaneous actions), their causal and threat orderings (OrderLifter), the simple
// temporal network over their times (the orderings separated by epsilon, each action's
// duration between its start and its end), and which actions run. A happening that would
// make the network inconsistent is refused; every step can be taken back.
//
// A running action's end is in the network from its start on (as POPF keeps it), so what
// the end will have to follow is known before the end is applied: every happening that
// interferes with the end while the action runs must come before it, and of two running
// actions the one whose end would break the other's invariant must end last. A partial
// plan whose actions can no longer all end in time is refused as soon as that is so, not
// only when an end is tried.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "planner/temporal/order_lifter.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/stn.h"

namespace mars::planner::temporal {

class PartialPlan {
 public:
  // `owner` (per operator: its agent, or -1; null: no agents) makes each agent do one
  // action at a time: no start (or instantaneous action) of an agent while one of its
  // actions runs, and each after the end of the agent's last one.
  PartialPlan(const SnapActions& snaps, double epsilon, const std::vector<int>* owner = nullptr);

  // Appends `op` when the network stays consistent; false (and nothing changed) when not,
  // or when `op` is the end of an action that does not run or the start of one that does
  // (an action never overlaps itself). Whether `op` is applicable in the state is the
  // caller's to check.
  bool append(int op);
  void truncate(int steps);  // keeps the first `steps` happenings
  int size() const { return lifter_.size(); }
  int op(int step) const { return lifter_.op(step); }
  double time(int step) const { return stn_.earliest(point_of_step_[step]); }
  // The step that started a running action, or -1.
  int running_start(int action) const { return running_start_[action]; }
  // For an end, the step of its start; for a start, the step of its end or -1 while it runs.
  int partner(int step) const { return partner_[step]; }
  int num_running() const { return num_running_; }
  // The earliest time at which every happening so far has happened and every running
  // action could end: a lower bound on the makespan of any plan extending this one.
  double makespan_bound() const;
  // When each variable took its current value (the time of the step that last wrote it, 0
  // for the initial state's), and each running action with its start time.
  void availability(std::vector<double>& available,
                    std::vector<std::pair<int, double>>& running) const;

 private:
  // Adds the constraints of a new happening at `point`; false when inconsistent.
  bool order_new_step(int op, int point);
  bool order_against_running(int op, int point, int self);

  const SnapActions& snaps_;
  double epsilon_;
  OrderLifter lifter_;
  SimpleTemporalNetwork stn_;
  std::vector<std::size_t> marks_;  // the network's mark before each step
  std::vector<int> point_of_step_;
  std::vector<int> running_start_;  // per action: the step of its start while it runs, or -1
  std::vector<int> end_point_;      // per action: its end's point while it runs, or -1
  std::vector<int> running_list_;   // the running actions, in start order
  std::vector<int> partner_;
  int num_running_ = 0;
  std::vector<int> preds_;
  const std::vector<int>* owner_;
  std::vector<int> agent_last_;     // per agent: the step that ended its last action, or -1
  std::vector<int> previous_last_;  // per step: its agent's agent_last_ before it (undo)
  std::vector<char> agent_busy_;    // per agent: one of its actions runs
};

}  // namespace mars::planner::temporal
