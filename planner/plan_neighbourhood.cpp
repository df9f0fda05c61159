#include "planner/plan_neighbourhood.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.h"

namespace mars::planner {

PlanNeighbourhoodSearch::PlanNeighbourhoodSearch(const sas::Task& task, bool rejoin_kernels)
    : SearchEngine(task, CostType::Normal), rejoin_kernels_(rejoin_kernels) {}

void PlanNeighbourhoodSearch::centre(const Plan& plan, long long size) {
  plan_operators_ = plan.operators;
  if (rejoin_kernels_) {
    kernels_ = plan_kernels(task_, plan);
  } else {  // the goal alone, as the kernel of the last step
    kernels_.kernels.assign(1, task_.goal);
    kernels_.suffix_cost.assign(1, 0);
  }
  size_ = std::max<long long>(size, static_cast<long long>(plan.operators.size()) + 1);
  visited_ = 0;
  exhausted_ = false;
  ++round_;
  queue_.clear();
  queue_head_ = 0;
  plan_.reset();
  phase_ = Phase::Seed;
}

void PlanNeighbourhoodSearch::grow_per_state() {
  const auto n = static_cast<std::size_t>(registry_.size());
  if (first_edge_.size() >= n) return;
  const std::size_t capacity = std::max(n, first_edge_.size() * 3 / 2);
  first_edge_.resize(capacity, -1);
  num_edges_.resize(capacity, 0);
  visited_in_round_.resize(capacity, 0);
}

void PlanNeighbourhoodSearch::visit(StateId id) {
  grow_per_state();
  if (visited_in_round_[id] == round_) return;
  visited_in_round_[id] = round_;
  queue_.push_back(id);
}

void PlanNeighbourhoodSearch::seed() {
  StateId id = initial_state_id();
  visit(id);
  for (int op : plan_operators_) {
    registry_.unpack(id, values_);
    id = successor_id(id, values_, op);
    visit(id);
  }
  phase_ = Phase::Explore;
}

void PlanNeighbourhoodSearch::expand(StateId id) {
  registry_.unpack(id, values_);
  applicable_.clear();
  successors_.applicable_operators(values_, applicable_);
  const int first = static_cast<int>(edges_.size());
  for (int op : applicable_) edges_.push_back({successor_id(id, values_, op), op});
  grow_per_state();
  first_edge_[id] = first;
  num_edges_[id] = static_cast<int>(applicable_.size());
  ++stats_.expanded;
}

void PlanNeighbourhoodSearch::start_shortest_path() {
  phase_ = Phase::ShortestPath;
  grow_per_state();
  steps_.assign(static_cast<std::size_t>(registry_.size()), std::numeric_limits<int>::max());
  for (StateInfo& s : info_)
    s = StateInfo{std::numeric_limits<int>::max(), -1, -1, -1, Status::New};
  const StateId start = initial_state_id();
  info(start).g = 0;
  steps_[start] = 0;
  open_ = BucketOpenList<Entry>();
  open_.push(0, Entry{start, 0, 0});
  best_total_ = std::numeric_limits<long long>::max();
  best_state_ = -1;
}

StepStatus PlanNeighbourhoodSearch::shortest_path_step() {
  if (open_.empty()) return finish();
  const Entry entry = open_.pop();
  if (entry.g >= best_total_) return finish();  // the rest costs as much or more
  StateInfo& s = info(entry.id);
  if (s.status == Status::Closed || entry.g != s.g || entry.steps != steps_[entry.id])
    return StepStatus::InProgress;  // stale
  s.status = Status::Closed;
  registry_.unpack(entry.id, values_);
  // The latest step whose kernel the state satisfies finishes cheapest; kernels further
  // back cost more than the best way already found.
  for (std::size_t j = kernels_.kernels.size(); j-- > 0;) {
    if (entry.g + kernels_.suffix_cost[j] >= best_total_) break;
    if (satisfies(values_, kernels_.kernels[j])) {
      best_total_ = entry.g + kernels_.suffix_cost[j];
      best_state_ = entry.id;
      best_j_ = j;
      break;
    }
  }
  const int begin = first_edge_[entry.id];
  if (begin < 0) return StepStatus::InProgress;  // met but not expanded: a leaf of the graph
  for (int e = begin; e < begin + num_edges_[entry.id]; ++e) {
    const Edge& edge = edges_[e];
    const int g = entry.g + cost(edge.op);
    const int steps = entry.steps + 1;
    StateInfo& c = info(edge.to);
    if (c.status == Status::Closed || g >= best_total_) continue;
    if (g < c.g || (g == c.g && steps < steps_[edge.to])) {
      c.g = g;
      c.parent = entry.id;
      c.op = edge.op;
      c.status = Status::Open;
      steps_[edge.to] = steps;
      open_.push(g, Entry{edge.to, g, steps});
    }
  }
  return StepStatus::InProgress;
}

StepStatus PlanNeighbourhoodSearch::finish() {
  phase_ = Phase::Idle;
  if (best_state_ < 0) return StepStatus::Failed;  // not met: the old plan is a path here
  set_solution(best_state_);
  Plan& plan = *plan_;
  const std::size_t rest = plan_operators_.size() + 1 - kernels_.kernels.size();
  for (std::size_t j = best_j_ + rest; j < plan_operators_.size(); ++j) {
    plan.operators.push_back(plan_operators_[j]);
    plan.cost += task_.operators[plan_operators_[j]].cost;
  }
  const auto states = execute(task_, task_.initial_state, plan.operators);
  if (!satisfies_goal(task_, states.back()))
    throw InternalError("plan neighbourhood: a kernel let through a plan that misses the goal");
  return StepStatus::Solved;
}

StepStatus PlanNeighbourhoodSearch::step() {
  switch (phase_) {
    case Phase::Idle:
      throw InternalError("plan neighbourhood: run() before centre()");
    case Phase::Seed:
      seed();
      return StepStatus::InProgress;
    case Phase::Explore:
      // A state met in an earlier round keeps its edges: only new states are expanded.
      for (int batch = 0; batch < 64; ++batch) {
        if (queue_head_ == queue_.size()) {
          exhausted_ = true;
          start_shortest_path();
          break;
        }
        if (visited_ >= size_) {
          start_shortest_path();
          break;
        }
        const StateId id = queue_[queue_head_++];
        ++visited_;
        grow_per_state();
        if (first_edge_[id] < 0) expand(id);
        for (int e = first_edge_[id]; e < first_edge_[id] + num_edges_[id]; ++e)
          visit(edges_[e].to);
      }
      return StepStatus::InProgress;
    case Phase::ShortestPath:
      return shortest_path_step();
  }
  return StepStatus::Failed;
}

std::string PlanNeighbourhoodSearch::progress_line() const {
  return fmt::format(
      "plan neighbourhood: {} of {} states around the plan, graph {} states ({} expanded), "
      "{} edges{}",
      visited_, size_, registry_.size(), stats_.expanded, edges_.size(),
      phase_ == Phase::ShortestPath ? ", shortest path" : "");
}

}  // namespace mars::planner
