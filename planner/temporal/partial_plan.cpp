#include "planner/temporal/partial_plan.h"

#include <algorithm>

namespace mars::planner::temporal {

PartialPlan::PartialPlan(const SnapActions& snaps, double epsilon, const std::vector<int>* owner)
    : snaps_(snaps),
      epsilon_(epsilon),
      lifter_(snaps),
      running_start_(snaps.num_actions(), -1),
      owner_(owner) {
  if (owner_ != nullptr) {
    const int agents = owner_->empty() ? 0 : *std::max_element(owner_->begin(), owner_->end()) + 1;
    agent_last_.assign(agents, -1);
  }
}

bool PartialPlan::append(int op) {
  const SnapKind kind = snaps_.kind(op);
  const int action = snaps_.action_of(op);
  if (kind == SnapKind::End && running_start_[action] < 0) return false;
  if (kind == SnapKind::Start && running_start_[action] >= 0) return false;
  const std::size_t mark = stn_.mark();
  const int step = stn_.add_point();
  lifter_.predecessors(op, preds_);
  bool consistent = true;
  for (const int p : preds_)
    if (!stn_.add_constraint(p, step, epsilon_)) {
      consistent = false;
      break;
    }
  const int agent = owner_ != nullptr ? (*owner_)[op] : -1;
  if (consistent && agent >= 0 && kind != SnapKind::End && agent_last_[agent] >= 0)
    consistent = stn_.add_constraint(agent_last_[agent], step, epsilon_);
  if (consistent && kind == SnapKind::End) {
    const int start = running_start_[action];
    const sas::DurativeAction& a = snaps_.action(action);
    consistent = stn_.add_constraint(start, step, a.min_duration) &&
                 stn_.add_constraint(step, start, -a.max_duration);
  }
  if (!consistent) {
    stn_.undo_to(mark);
    return false;
  }
  marks_.push_back(mark);
  lifter_.append(op);
  partner_.push_back(-1);
  // An end (or an instantaneous action) is its agent's last so far.
  previous_last_.push_back(agent >= 0 ? agent_last_[agent] : -1);
  if (agent >= 0 && kind != SnapKind::Start) agent_last_[agent] = step;
  if (kind == SnapKind::Start) {
    running_start_[action] = step;
    ++num_running_;
  } else if (kind == SnapKind::End) {
    const int start = running_start_[action];
    partner_[step] = start;
    partner_[start] = step;
    running_start_[action] = -1;
    --num_running_;
  }
  return true;
}

void PartialPlan::truncate(int steps) {
  if (steps >= size()) return;
  for (int step = size() - 1; step >= steps; --step) {
    const int op = lifter_.op(step);
    const int action = snaps_.action_of(op);
    if (owner_ != nullptr && (*owner_)[op] >= 0) agent_last_[(*owner_)[op]] = previous_last_[step];
    if (snaps_.kind(op) == SnapKind::Start) {
      running_start_[action] = -1;
      --num_running_;
    } else if (snaps_.kind(op) == SnapKind::End) {
      const int start = partner_[step];
      running_start_[action] = start;
      partner_[start] = -1;
      ++num_running_;
    }
  }
  stn_.undo_to(marks_[steps]);
  marks_.resize(steps);
  partner_.resize(steps);
  previous_last_.resize(steps);
  lifter_.truncate(steps);
}

double PartialPlan::makespan_bound() const {
  double bound = 0;
  for (int step = 0; step < size(); ++step) {
    double t = stn_.earliest(step);
    const int op = lifter_.op(step);
    if (snaps_.kind(op) == SnapKind::Start && partner_[step] < 0)
      t += snaps_.action(snaps_.action_of(op)).min_duration;
    bound = std::max(bound, t);
  }
  return bound;
}

void PartialPlan::availability(std::vector<double>& available,
                               std::vector<std::pair<int, double>>& running) const {
  const int n = snaps_.task().num_variables();
  available.resize(n);
  for (int var = 0; var < n; ++var) {
    const int step = lifter_.last_writer(var);
    available[var] = step < 0 ? 0.0 : stn_.earliest(step);
  }
  running.clear();
  for (int step = 0; step < size(); ++step)
    if (snaps_.kind(lifter_.op(step)) == SnapKind::Start && partner_[step] < 0)
      running.push_back({snaps_.action_of(lifter_.op(step)), stn_.earliest(step)});
}

}  // namespace mars::planner::temporal
