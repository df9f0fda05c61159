#include "planner/eager_search.h"

#include <fmt/format.h>

#include "core/progress.h"

namespace mars::planner {

EagerSearch::EagerSearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic, Kind kind,
                         int weight, CostType cost_type)
    : SearchEngine(task, cost_type),
      heuristic_(std::move(heuristic)),
      kind_(kind),
      weight_(weight) {}

void EagerSearch::push(StateId id, int g, int h) {
  if (kind_ == Kind::Greedy)
    open_.push(h, 0, Entry{id, g});
  else
    open_.push(static_cast<long long>(g) + static_cast<long long>(weight_) * h, h, Entry{id, g});
}

StepStatus EagerSearch::step() {
  if (!started_) {
    started_ = true;
    const StateId id = initial_state_id();
    const int h = heuristic_->evaluate(task_.initial_state);
    ++stats_.evaluated;
    if (h == Heuristic::kDeadEnd) return StepStatus::Failed;
    progress("initial h = {}", h);
    info(id).h = h;
    info(id).status = Status::Open;
    best_h_ = h;
    push(id, 0, h);
    return StepStatus::InProgress;
  }
  if (open_.empty()) return StepStatus::Failed;
  const Entry entry = open_.pop();
  {
    StateInfo& s = info(entry.id);
    if (s.status == Status::Closed || entry.g != s.g) return StepStatus::InProgress;  // stale
    s.status = Status::Closed;
    f_bound_ = std::max(f_bound_, static_cast<long long>(s.g) + s.h);
  }
  ++stats_.expanded;
  registry_.unpack(entry.id, values_);
  if (is_goal(values_)) {
    set_solution(entry.id);
    return StepStatus::Solved;
  }
  applicable_.clear();
  successors_.applicable_operators(values_, applicable_);
  for (int op : applicable_) {
    const StateId child = successor_id(entry.id, values_, op);
    const int g = entry.g + cost(op);
    StateInfo& c = info(child);
    if (c.status == Status::DeadEnd) continue;
    if (c.status == Status::New) {
      registry_.unpack(child, child_values_);
      const int h = heuristic_->evaluate(child_values_);
      ++stats_.evaluated;
      if (h == Heuristic::kDeadEnd) {
        c.status = Status::DeadEnd;
        continue;
      }
      c = StateInfo{g, h, entry.id, op, Status::Open};
      if (best_h_ < 0 || h < best_h_) best_h_ = h;
      push(child, g, h);
    } else if (kind_ != Kind::Greedy && g < c.g) {
      c.g = g;
      c.parent = entry.id;
      c.op = op;
      c.status = Status::Open;  // reopens a closed state
      push(child, g, c.h);
    }
  }
  return StepStatus::InProgress;
}

std::string EagerSearch::progress_line() const {
  if (kind_ == Kind::Greedy)
    return fmt::format("expanded {}, evaluated {}, states {}, best h {}", stats_.expanded,
                       stats_.evaluated, registry_.size(), best_h_);
  return fmt::format("expanded {}, evaluated {}, states {}, f bound {}, best h {}", stats_.expanded,
                     stats_.evaluated, registry_.size(), f_bound_, best_h_);
}

}  // namespace mars::planner
