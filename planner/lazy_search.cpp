#include "planner/lazy_search.h"

#include <fmt/format.h>

#include <algorithm>

namespace mars::planner {

LazySearch::LazySearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic,
                       std::shared_ptr<const LandmarkCount> landmarks, CostType cost_type,
                       const LazyOptions& options)
    : SearchEngine(task, cost_type),
      heuristic_(std::move(heuristic)),
      options_(options),
      landmarks_(std::move(landmarks)),
      is_preferred_(task.operators.size(), 0) {
  options_.use_preferred = options_.use_preferred && heuristic_->computes_preferred();
  if (landmarks_ && landmarks_->num_landmarks() == 0) landmarks_.reset();
  if (!landmarks_) options_.landmark_preferred = false;
  bounded_ = options_.bound != std::numeric_limits<long long>::max();
}

long long& LazySearch::real_g(StateId id) {
  if (real_g_.size() <= static_cast<std::size_t>(id))
    real_g_.resize(static_cast<std::size_t>(registry_.size()) * 3 / 2 + 1, 0);
  return real_g_[id];
}

std::uint64_t* LazySearch::landmark_data(StateId id) {
  const std::size_t words = 2 * static_cast<std::size_t>(landmarks_->words());
  if (landmark_data_.size() < static_cast<std::size_t>(registry_.size()) * words)
    landmark_data_.resize(static_cast<std::size_t>(registry_.size()) * words * 3 / 2 + words);
  return landmark_data_.data() + static_cast<std::size_t>(id) * words;
}

void LazySearch::expand(StateId id, int h, int h_landmarks) {
  applicable_.clear();
  successors_.applicable_operators(values_, applicable_);
  if (options_.reverse_successors) std::reverse(applicable_.begin(), applicable_.end());
  marked_.clear();
  if (options_.use_preferred)
    for (int op : heuristic_->preferred_operators()) {
      is_preferred_[op] = 1;
      marked_.push_back(op);
    }
  if (options_.landmark_preferred) {
    const std::uint64_t* data = landmark_data(id);
    for (int op : applicable_)
      if (!is_preferred_[op] && landmarks_->achieves_future(task_.operators[op], values_, data)) {
        is_preferred_[op] = 1;
        marked_.push_back(op);
      }
  }
  const int g = info(id).g;
  const long long bound_left = bounded_ ? options_.bound - real_g(id) : 0;
  const int w = options_.weight;
  for (int op : applicable_) {
    if (bounded_ && task_.operators[op].cost >= bound_left) continue;
    const Entry entry{id, op};
    const int child_g = g + cost(op);
    queues_[0].push(w, child_g, h, entry);
    if (is_preferred_[op]) queues_[1].push(w, child_g, h, entry);
    if (landmarks_) {
      queues_[2].push(w, child_g, h_landmarks, entry);
      if (is_preferred_[op]) queues_[3].push(w, child_g, h_landmarks, entry);
    }
  }
  for (int op : marked_) is_preferred_[op] = 0;
}

StepStatus LazySearch::step() {
  if (!started_) {
    started_ = true;
    const StateId id = initial_state_id();
    values_ = task_.initial_state;
    if (is_goal(values_)) {
      set_solution(id);
      return StepStatus::Solved;
    }
    const int h = heuristic_->evaluate(values_);
    ++stats_.evaluated;
    if (h == Heuristic::kDeadEnd) return StepStatus::Failed;
    info(id) = StateInfo{0, h, -1, -1, Status::Closed};
    if (bounded_) real_g(id) = 0;
    ++stats_.expanded;
    best_h_ = h;
    int h_landmarks = 0;
    if (landmarks_) {
      landmarks_->initial(values_, landmark_data(id));
      h_landmarks = best_landmarks_ = landmarks_->evaluate(values_, landmark_data(id));
      if (h_landmarks == Heuristic::kDeadEnd) return StepStatus::Failed;
    }
    expand(id, h, h_landmarks);
    return StepStatus::InProgress;
  }
  // Alternation: the non-empty queue that has had the fewest turns (boosts subtract
  // turns from the preferred queues); ties go to the lower index.
  int chosen = -1;
  for (int q = 0; q < 4; ++q)
    if (!queues_[q].empty() && (chosen < 0 || priority_[q] < priority_[chosen])) chosen = q;
  if (chosen < 0) return StepStatus::Failed;
  const Entry entry = queues_[chosen].pop();
  ++priority_[chosen];
  registry_.unpack(entry.parent, values_);
  const StateId child = successor_id(entry.parent, values_, entry.op);
  const int g = info(entry.parent).g + cost(entry.op);
  // A closed state reached more cheaply is evaluated and expanded again (the landmarks
  // are the new path's).
  const bool reopen =
      options_.reopen_closed && info(child).status == Status::Closed && g < info(child).g;
  if (info(child).status != Status::New && !reopen) return StepStatus::InProgress;
  if (bounded_) {
    const long long child_real_g = real_g(entry.parent) + task_.operators[entry.op].cost;
    if (child_real_g >= options_.bound) return StepStatus::InProgress;
    real_g(child) = child_real_g;
  }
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
  int h_landmarks = 0;
  if (landmarks_) {
    std::uint64_t* mine = landmark_data(child);  // may grow the array: take the parent after
    landmarks_->successor(landmark_data(entry.parent), values_, mine);
    h_landmarks = landmarks_->evaluate(values_, mine);
    if (h_landmarks == Heuristic::kDeadEnd) {
      info(child).status = Status::DeadEnd;
      return StepStatus::InProgress;
    }
  }
  info(child).h = h;
  ++stats_.expanded;
  bool progress = false;
  if (h < best_h_) {
    best_h_ = h;
    progress = true;
  }
  if (landmarks_ && h_landmarks < best_landmarks_) {
    best_landmarks_ = h_landmarks;
    progress = true;
  }
  if (progress) {
    evaluated_at_progress_ = stats_.evaluated;
    if (options_.use_preferred || options_.landmark_preferred) {
      priority_[1] -= options_.boost;
      priority_[3] -= options_.boost;
    }
  }
  expand(child, h, h_landmarks);
  return StepStatus::InProgress;
}

std::string LazySearch::progress_line() const {
  if (landmarks_)
    return fmt::format("expanded {}, evaluated {}, states {}, best h {}, landmarks left {}",
                       stats_.expanded, stats_.evaluated, registry_.size(), best_h_,
                       best_landmarks_);
  return fmt::format("expanded {}, evaluated {}, states {}, best h {}", stats_.expanded,
                     stats_.evaluated, registry_.size(), best_h_);
}

}  // namespace mars::planner
