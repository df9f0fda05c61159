#include "planner/lazy_search.h"

#include <fmt/format.h>

namespace mars::planner {

LazySearch::LazySearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic,
                       CostType cost_type, bool use_preferred, int boost)
    : SearchEngine(task, cost_type), heuristic_(std::move(heuristic)),
      use_preferred_(use_preferred && heuristic_->computes_preferred()), boost_(boost),
      is_preferred_(task.operators.size(), 0) {}

void LazySearch::expand(StateId id, int h) {
  applicable_.clear();
  successors_.applicable_operators(values_, applicable_);
  if (use_preferred_)
    for (int op : heuristic_->preferred_operators()) is_preferred_[op] = 1;
  for (int op : applicable_) {
    all_.push(h, Entry{id, op});
    if (is_preferred_[op]) preferred_.push(h, Entry{id, op});
  }
  if (use_preferred_)
    for (int op : heuristic_->preferred_operators()) is_preferred_[op] = 0;
}

StepStatus LazySearch::step() {
  if (!started_) {
    started_ = true;
    std::vector<PackedWord> packed(packer_.num_words());
    packer_.pack(task_.initial_state, packed.data());
    const StateId id = registry_.insert(packed.data()).first;
    info_.emplace_back();
    values_ = task_.initial_state;
    if (is_goal(values_)) {
      set_solution(id);
      return StepStatus::Solved;
    }
    const int h = heuristic_->evaluate(values_);
    ++stats_.evaluated;
    if (h == Heuristic::kDeadEnd) return StepStatus::Failed;
    info(id) = StateInfo{0, h, -1, -1, Status::Closed};
    ++stats_.expanded;
    best_h_ = h;
    expand(id, h);
    return StepStatus::InProgress;
  }
  // Alternation: the non-empty queue that has had the fewest turns (boosts subtract
  // turns from the preferred queue); ties go to the queue of all successors.
  Entry entry;
  if (!preferred_.empty() && (all_.empty() || priority_preferred_ < priority_all_)) {
    entry = preferred_.pop();
    ++priority_preferred_;
  } else if (!all_.empty()) {
    entry = all_.pop();
    ++priority_all_;
  } else {
    return StepStatus::Failed;
  }
  registry_.unpack(entry.parent, values_);
  const StateId child = successor_id(entry.parent, values_, entry.op);
  if (info(child).status != Status::New) return StepStatus::InProgress;
  const int g = info(entry.parent).g + cost(entry.op);
  registry_.unpack(child, values_);
  info(child) = StateInfo{g, -1, entry.parent, entry.op, Status::Closed};
  if (is_goal(values_)) {
    set_solution(child);
    return StepStatus::Solved;
  }
  const int h = heuristic_->evaluate(values_);
  ++stats_.evaluated;
  if (h == Heuristic::kDeadEnd) {
    info(child).status = Status::DeadEnd;
    return StepStatus::InProgress;
  }
  info(child).h = h;
  ++stats_.expanded;
  if (h < best_h_) {
    best_h_ = h;
    if (use_preferred_) priority_preferred_ -= boost_;
  }
  expand(child, h);
  return StepStatus::InProgress;
}

std::string LazySearch::progress_line() const {
  return fmt::format("expanded {}, evaluated {}, states {}, best h {}", stats_.expanded,
                     stats_.evaluated, registry_.size(), best_h_);
}

}  // namespace mars::planner
