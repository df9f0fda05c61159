#include "planner/temporal/partial_plan.h"

#include <algorithm>

namespace mars::planner::temporal {

PartialPlan::PartialPlan(const SnapActions& snaps, double epsilon, const std::vector<int>* owner)
    : snaps_(snaps),
      epsilon_(epsilon),
      lifter_(snaps),
      running_start_(snaps.num_actions(), -1),
      end_point_(snaps.num_actions(), -1),
      owner_(owner) {
  if (owner_ != nullptr) {
    const int agents = owner_->empty() ? 0 : *std::max_element(owner_->begin(), owner_->end()) + 1;
    agent_last_.assign(agents, -1);
    agent_busy_.assign(agents, 0);
  }
}

bool PartialPlan::order_against_running(int op, int point, int self) {
  // Every running action's end comes later in the sequence: after what interferes with it.
  for (const int a : running_list_) {
    if (a == self) continue;
    if (snaps_.interfere(op, snaps_.action(a).end_operator) &&
        !stn_.add_constraint(point, end_point_[a], epsilon_))
      return false;
  }
  return true;
}

bool PartialPlan::order_new_step(int op, int point) {
  lifter_.predecessors(op, preds_);
  for (const int p : preds_)
    if (!stn_.add_constraint(point_of_step_[p], point, epsilon_)) return false;
  const SnapKind kind = snaps_.kind(op);
  const int action = snaps_.action_of(op);
  const int agent = owner_ != nullptr ? (*owner_)[op] : -1;
  if (agent >= 0 && kind != SnapKind::End && agent_last_[agent] >= 0 &&
      !stn_.add_constraint(point_of_step_[agent_last_[agent]], point, epsilon_))
    return false;
  return order_against_running(op, point, kind == SnapKind::End ? action : -1);
}

bool PartialPlan::append(int op) {
  const SnapKind kind = snaps_.kind(op);
  const int action = snaps_.action_of(op);
  if (kind == SnapKind::End && running_start_[action] < 0) return false;
  if (kind == SnapKind::Start && running_start_[action] >= 0) return false;
  const int agent = owner_ != nullptr ? (*owner_)[op] : -1;
  if (agent >= 0 && kind != SnapKind::End && agent_busy_[agent]) return false;
  const std::size_t mark = stn_.mark();
  const int point = kind == SnapKind::End ? end_point_[action] : stn_.add_point();
  bool consistent = order_new_step(op, point);
  int end = -1;
  if (consistent && kind == SnapKind::Start) {
    // The end's point, from now on: its duration, what it will have to follow already, and
    // against each running action, which of the two must end last.
    const sas::DurativeAction& a = snaps_.action(action);
    end = stn_.add_point();
    consistent = stn_.add_constraint(point, end, a.min_duration) &&
                 stn_.add_constraint(end, point, -a.max_duration);
    lifter_.predecessors(a.end_operator, preds_);
    for (std::size_t i = 0; consistent && i < preds_.size(); ++i)
      consistent = stn_.add_constraint(point_of_step_[preds_[i]], end, epsilon_);
    for (std::size_t i = 0; consistent && i < running_list_.size(); ++i) {
      const int other = running_list_[i];
      if (snaps_.end_breaks_invariant(other, action))
        consistent = stn_.add_constraint(end, end_point_[other], epsilon_);
      if (consistent && snaps_.end_breaks_invariant(action, other))
        consistent = stn_.add_constraint(end_point_[other], end, epsilon_);
    }
  }
  if (!consistent) {
    stn_.undo_to(mark);
    return false;
  }
  const int step = size();
  marks_.push_back(mark);
  point_of_step_.push_back(point);
  lifter_.append(op);
  partner_.push_back(-1);
  // An end (or an instantaneous action) is its agent's last so far.
  if (agent >= 0 && kind == SnapKind::Start) agent_busy_[agent] = 1;
  if (agent >= 0 && kind == SnapKind::End) agent_busy_[agent] = 0;
  previous_last_.push_back(agent >= 0 ? agent_last_[agent] : -1);
  if (agent >= 0 && kind != SnapKind::Start) agent_last_[agent] = step;
  if (kind == SnapKind::Start) {
    running_start_[action] = step;
    end_point_[action] = end;
    running_list_.push_back(action);
    ++num_running_;
  } else if (kind == SnapKind::End) {
    const int start = running_start_[action];
    partner_[step] = start;
    partner_[start] = step;
    running_start_[action] = -1;
    end_point_[action] = -1;
    running_list_.erase(std::find(running_list_.begin(), running_list_.end(), action));
    --num_running_;
  }
  return true;
}

void PartialPlan::truncate(int steps) {
  if (steps >= size()) return;
  for (int step = size() - 1; step >= steps; --step) {
    const int op = lifter_.op(step);
    const int action = snaps_.action_of(op);
    if (owner_ != nullptr && (*owner_)[op] >= 0) {
      const int agent = (*owner_)[op];
      agent_last_[agent] = previous_last_[step];
      if (snaps_.kind(op) == SnapKind::Start) agent_busy_[agent] = 0;
      if (snaps_.kind(op) == SnapKind::End) agent_busy_[agent] = 1;
    }
    if (snaps_.kind(op) == SnapKind::Start) {
      running_start_[action] = -1;
      end_point_[action] = -1;
      running_list_.erase(std::find(running_list_.begin(), running_list_.end(), action));
      --num_running_;
    } else if (snaps_.kind(op) == SnapKind::End) {
      const int start = partner_[step];
      running_start_[action] = start;
      end_point_[action] = point_of_step_[step];
      partner_[start] = -1;
      // Back among the running actions in start order (the order only matters for speed).
      running_list_.push_back(action);
      ++num_running_;
    }
  }
  stn_.undo_to(marks_[steps]);
  marks_.resize(steps);
  point_of_step_.resize(steps);
  partner_.resize(steps);
  previous_last_.resize(steps);
  lifter_.truncate(steps);
}

double PartialPlan::makespan_bound() const {
  double bound = 0;
  for (int p = 0; p < stn_.size(); ++p) bound = std::max(bound, stn_.earliest(p));
  return bound;
}

void PartialPlan::availability(std::vector<double>& available,
                               std::vector<std::pair<int, double>>& running) const {
  const int n = snaps_.task().num_variables();
  available.resize(n);
  for (int var = 0; var < n; ++var) {
    const int step = lifter_.last_writer(var);
    available[var] = step < 0 ? 0.0 : time(step);
  }
  running.clear();
  for (const int a : running_list_) running.push_back({a, time(running_start_[a])});
}

}  // namespace mars::planner::temporal
