// Where a recovery may rejoin the plan, given the steps already done. A team runs its plan
// as a partial order (reactive/team/schedule.h): when other agents are ahead, the steps
// done are not the plan's first ones, and the kernels K_i of the total order (the goal
// regressed through a_{i+1} .. a_n) fit no state the team can be in. The kernels of the
// remaining steps do: the goal regressed through the steps not yet done, in plan order
// (an order the schedule allows, as the done steps come first). Position p of the table
// means "the remaining steps from the p-th on still run"; the steps before it were made
// needless by the recovery. With the plan's first steps done, the table is T''s own
// kernels (docs/ts-format.md, "Kernels of the remaining steps").
#pragma once

#include <span>
#include <string>
#include <vector>

#include "reactive/tprime/kernels.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

class Rejoins {
 public:
  // The plan's first `done` steps are done: T''s kernels as they are.
  static Rejoins prefix(const TransitionSystem& ts, int done);
  // `done` (per plan step) are done; throws UsageError naming a step when the done steps
  // first, then the others (each in plan order) do not run from the plan's initial state
  // to the goal: a done set the plan's order does not allow. `front`, a step not done, runs
  // first of the others: the step that had no effect (it was free, so nothing it follows is
  // still to run), which a recovery must then do the work of.
  static Rejoins of_done(const TransitionSystem& ts, const std::vector<char>& done, int front = -1);

  // The steps a state shows done: the plan's first `base` steps, then every later step (in
  // plan order) whose effects `state` has and that can run after the steps taken as done so
  // far. A team ahead of the plan's order, seen by someone who was not told which steps ran.
  static std::vector<char> done_by_state(const TransitionSystem& ts, int base,
                                         std::span<const int> state);

  // Positions first() .. size(): rejoining at p runs step_at(p) .. step_at(size() - 1).
  int first() const { return first_; }
  int size() const { return static_cast<int>(order_.size()); }
  // The plan step at position p (0-based index into ts.plan.operators).
  int step_at(int p) const { return order_[p]; }
  // The position of plan step `step`, or -1 when it is done.
  int position_of(int step) const;
  const PartialState& kernel(int p) const { return kernels_[p]; }
  long long suffix_cost(int p) const { return suffix_cost_[p]; }
  const std::vector<PartialState>& kernels() const { return kernels_; }
  const std::vector<long long>& suffix_costs() const { return suffix_cost_; }
  // The done steps are the plan's first ones: positions are plan steps, and what T'
  // stores (rejoin_step, cost_to_go) speaks of them.
  bool total_order() const { return total_order_; }
  // The plan steps from position p on, in order.
  std::vector<int> steps_from(int p) const;

 private:
  std::vector<int> order_;  // done steps (plan order), then the remaining ones (plan order)
  int first_ = 0;
  std::vector<PartialState> kernels_;  // per position 0 .. size()
  std::vector<long long> suffix_cost_;
  bool total_order_ = true;
};

}  // namespace mars::reactive
