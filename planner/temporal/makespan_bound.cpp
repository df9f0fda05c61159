#include "planner/temporal/makespan_bound.h"

#include <algorithm>
#include <functional>
#include <queue>

namespace mars::planner::temporal {

MakespanBound::MakespanBound(const SnapActions& snaps) : snaps_(snaps) {
  const sas::Task& task = snaps.task();
  for (const sas::Variable& v : task.variables) {
    offsets_.push_back(num_facts_);
    num_facts_ += v.domain_size();
  }
  const int num_props = num_facts_ + snaps.num_actions();
  precondition_of_.resize(num_props);
  num_preconditions_.assign(task.num_operators(), 0);
  adds_.resize(task.num_operators());
  pre_props_.resize(task.num_operators());
  for (int op = 0; op < task.num_operators(); ++op) {
    std::vector<sas::Fact> pre = task.operators[op].preconditions;
    const int action = snaps.action_of(op);
    if (snaps.kind(op) == SnapKind::End) {
      const sas::DurativeAction& a = snaps.action(action);
      pre.insert(pre.end(), a.over_all.begin(), a.over_all.end());
      precondition_of_[num_facts_ + action].push_back({op, a.min_duration});
      ++num_preconditions_[op];
    }
    std::sort(pre.begin(), pre.end());
    pre.erase(std::unique(pre.begin(), pre.end()), pre.end());
    for (const sas::Fact& f : pre) {
      precondition_of_[prop(f.var, f.value)].push_back({op, 0.0});
      pre_props_[op].push_back(prop(f.var, f.value));
    }
    if (snaps.kind(op) == SnapKind::End) pre_props_[op].push_back(num_facts_ + action);
    num_preconditions_[op] += static_cast<int>(pre.size());
    // Effect conditions are relaxed away: more facts sooner keeps the bound a bound.
    for (const sas::Effect& e : task.operators[op].effects)
      adds_[op].push_back(prop(e.var, e.value));
    if (snaps.kind(op) == SnapKind::Start) adds_[op].push_back(num_facts_ + action);
  }
  for (const sas::Fact& g : task.goal) goals_.push_back(prop(g.var, g.value));
  time_.resize(num_props);
  achiever_.resize(num_props);
  marked_.assign(num_props, 0);
  op_marked_.assign(task.num_operators(), 0);
  unsatisfied_.resize(task.num_operators());
  ready_.resize(task.num_operators());
}

double MakespanBound::evaluate(const std::vector<int>& state, const std::vector<double>& available,
                               const std::vector<std::pair<int, double>>& running) {
  std::fill(time_.begin(), time_.end(), kUnreachable);
  std::fill(achiever_.begin(), achiever_.end(), -1);
  running_ends_.clear();
  for (const auto& [action, since] : running)
    running_ends_.push_back(snaps_.action(action).end_operator);
  std::copy(num_preconditions_.begin(), num_preconditions_.end(), unsatisfied_.begin());
  std::fill(ready_.begin(), ready_.end(), 0.0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  int by = -1;  // the operator firing, for reach()
  auto reach = [&](int p, double t) {
    if (t < time_[p]) {
      time_[p] = t;
      achiever_[p] = by;
      queue.push({t, p});
    }
  };
  for (int var = 0; var < static_cast<int>(state.size()); ++var)
    reach(prop(var, state[var]), available[var]);
  for (const auto& [action, since] : running) reach(num_facts_ + action, since);
  auto fire = [&](int op, double t) {
    by = op;
    for (const int p : adds_[op]) reach(p, t);
    by = -1;
  };
  for (int op = 0; op < static_cast<int>(unsatisfied_.size()); ++op)
    if (unsatisfied_[op] == 0) fire(op, 0.0);
  // An end is due when its "started" fact is in; a running action's end counts, the others
  // only when the goal needs them (any action of the relaxation may be left unended).
  std::vector<double> end_time(snaps_.num_actions(), kUnreachable);
  while (!queue.empty()) {
    const auto [t, p] = queue.top();
    queue.pop();
    if (t > time_[p]) continue;
    for (const Edge& e : precondition_of_[p]) {
      ready_[e.op] = std::max(ready_[e.op], t + e.delay);
      if (--unsatisfied_[e.op] == 0) {
        const int action = snaps_.action_of(e.op);
        if (snaps_.kind(e.op) == SnapKind::End) end_time[action] = ready_[e.op];
        fire(e.op, ready_[e.op]);
      }
    }
  }
  double bound = 0;
  for (const int g : goals_) bound = std::max(bound, time_[g]);
  for (const auto& [action, since] : running) bound = std::max(bound, end_time[action]);
  return bound;
}

int MakespanBound::relaxed_plan(std::vector<int>& preferred) {
  preferred.clear();
  for (const int op : marked_ops_) op_marked_[op] = 0;
  marked_ops_.clear();
  std::fill(marked_.begin(), marked_.end(), 0);
  stack_.assign(goals_.begin(), goals_.end());
  auto mark_op = [&](int op) {
    if (op_marked_[op]) return;
    op_marked_[op] = 1;
    marked_ops_.push_back(op);
    bool applicable = true;
    for (const int q : pre_props_[op]) {
      stack_.push_back(q);
      if (achiever_[q] >= 0) applicable = false;
    }
    if (applicable) preferred.push_back(op);
  };
  for (const int end : running_ends_) mark_op(end);
  while (!stack_.empty()) {
    const int p = stack_.back();
    stack_.pop_back();
    if (marked_[p]) continue;
    marked_[p] = 1;
    if (achiever_[p] >= 0) mark_op(achiever_[p]);
  }
  std::sort(preferred.begin(), preferred.end());
  return static_cast<int>(marked_ops_.size());
}

}  // namespace mars::planner::temporal
