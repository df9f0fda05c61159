#include "reactive/tprime/rejoins.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "planner/plan.h"

namespace mars::reactive {

Rejoins Rejoins::prefix(const TransitionSystem& ts, int done) {
  Rejoins r;
  const int n = ts.plan_length();
  r.order_.resize(n);
  for (int i = 0; i < n; ++i) r.order_[i] = i;
  r.first_ = std::clamp(done, 0, n);
  r.kernels_ = ts.kernels;
  r.suffix_cost_ = ts.suffix_cost;
  r.total_order_ = true;
  return r;
}

Rejoins Rejoins::of_done(const TransitionSystem& ts, const std::vector<char>& done, int front) {
  const int n = ts.plan_length();
  if (static_cast<int>(done.size()) != n)
    throw InternalError("Rejoins::of_done: one flag per plan step expected");
  if (front >= 0 && (front >= n || done[front]))
    throw InternalError("Rejoins::of_done: the front step must be one not done");
  int prefix = 0;
  while (prefix < n && done[prefix]) ++prefix;
  bool is_prefix = true;
  for (int i = prefix; i < n; ++i) is_prefix = is_prefix && !done[i];
  if (is_prefix && (front < 0 || front == prefix)) return Rejoins::prefix(ts, prefix);

  Rejoins r;
  r.total_order_ = false;
  for (int i = 0; i < n; ++i)
    if (done[i]) r.order_.push_back(i);
  r.first_ = static_cast<int>(r.order_.size());
  if (front >= 0) r.order_.push_back(front);
  for (int i = 0; i < n; ++i)
    if (!done[i] && i != front) r.order_.push_back(i);
  std::vector<int> ops;
  for (int step : r.order_) ops.push_back(ts.plan.operators[step]);
  // The states along this order, from the plan's initial state (the plan states of T' are
  // s_0 ..; the first is the task's initial state).
  std::vector<std::vector<int>> states{ts.state(ts.plan_state_ids.at(0))};
  for (std::size_t k = 0; k < ops.size(); ++k) {
    if (!planner::is_applicable(ts.task, states.back(), ops[k]))
      throw UsageError(fmt::format(
          "the done steps do not fit the plan's order: with the done steps first, step {} ({}) "
          "cannot run",
          r.order_[k] + 1, planner::pddl_action(ts.task.operators[ops[k]].name)));
    states.push_back(planner::successor(ts.task, states.back(), ops[k]));
  }
  if (!satisfies(states.back(), ts.task.goal))
    throw UsageError(
        "the done steps do not fit the plan's order: with the done steps first, the plan "
        "does not reach the goal");
  r.kernels_ = compute_kernels(ts.task, ops, states);
  r.suffix_cost_.assign(n + 1, 0);
  for (int p = n; p-- > 0;)
    r.suffix_cost_[p] = r.suffix_cost_[p + 1] + ts.task.operators[ops[p]].cost;
  return r;
}

std::vector<char> Rejoins::done_by_state(const TransitionSystem& ts, int base,
                                         std::span<const int> state) {
  const int n = ts.plan_length();
  std::vector<char> done(n, 0);
  base = std::clamp(base, 0, n);
  for (int i = 0; i < base; ++i) done[i] = 1;
  // The state after the done steps in plan order: a later step joins them when it runs
  // there and its effects are in `state`. Runs of the done steps are replayed from s_0 at
  // each candidate, as a step taken early changes the states of those after it.
  const std::vector<int> initial = ts.state(ts.plan_state_ids.at(0));
  const auto runs_to_goal = [&](const std::vector<char>& flags) {
    std::vector<int> s = initial;
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i < n; ++i) {
        if ((flags[i] != 0) != (pass == 0)) continue;
        const int op = ts.plan.operators[i];
        if (!planner::is_applicable(ts.task, s, op)) return false;
        s = planner::successor(ts.task, s, op);
      }
    return satisfies(s, ts.task.goal);
  };
  for (int i = base; i < n; ++i) {
    const sas::Operator& op = ts.task.operators[ts.plan.operators[i]];
    bool any = false, hold = true;
    for (const sas::Effect& e : op.effects) {
      if (!e.conditions.empty()) continue;
      any = true;
      hold = hold && state[e.var] == e.value;
    }
    if (!any || !hold) continue;
    done[i] = 1;
    if (!runs_to_goal(done)) done[i] = 0;
  }
  return done;
}

int Rejoins::position_of(int step) const {
  for (int p = first_; p < size(); ++p)
    if (order_[p] == step) return p;
  return -1;
}

std::vector<int> Rejoins::steps_from(int p) const {
  return std::vector<int>(order_.begin() + std::clamp(p, 0, size()), order_.end());
}

}  // namespace mars::reactive
