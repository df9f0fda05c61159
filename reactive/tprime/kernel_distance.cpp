#include "reactive/tprime/kernel_distance.h"

#include <algorithm>

namespace mars::reactive {

KernelDistance::KernelDistance(const sas::Task& task, const std::vector<char>& allowed,
                               const std::vector<PartialState>& kernels,
                               const std::vector<long long>& suffix_cost,
                               planner::CostType cost_type) {
  const int n = static_cast<int>(suffix_cost.size()) - 1;
  for (int j = 0; j <= n; ++j)
    suffix_.push_back(cost_type == planner::CostType::One ? n - j : suffix_cost[j]);
  // Runs: a fact continues its run when the previous kernel had it too.
  std::vector<int> open_run(task.num_variables(), -1);  // per variable: run of K_{j-1}
  for (int j = 0; j < static_cast<int>(kernels.size()); ++j) {
    std::vector<int> next_open(task.num_variables(), -1);
    for (const sas::Fact& f : kernels[j]) {
      const int r = open_run[f.var];
      if (r >= 0 && runs_[r].fact == f && runs_[r].last == j - 1) {
        runs_[r].last = j;
        next_open[f.var] = r;
      } else {
        next_open[f.var] = static_cast<int>(runs_.size());
        runs_.push_back({f, j, j});
      }
    }
    open_run = std::move(next_open);
  }
  sum_.assign(kernels.size() + 1, 0);
  dead_.assign(kernels.size() + 1, 0);
  task_.use_metric = task.use_metric;
  task_.variables = task.variables;
  task_.initial_state = task.initial_state;
  task_.goal = task.goal;
  for (int op = 0; op < task.num_operators(); ++op)
    if (allowed[op]) task_.operators.push_back(task.operators[op]);
  relaxation_ = std::make_unique<planner::RelaxationHeuristic>(task_, cost_type,
                                                               planner::RelaxedCombine::Add);
}

KernelDistance::~KernelDistance() = default;

long long KernelDistance::estimate(const std::vector<int>& state, int lo, int hi) {
  relaxation_->explore(state);
  // Difference arrays over [lo, hi]: each run adds its fact's cost to the steps it covers.
  std::fill(sum_.begin() + lo, sum_.begin() + hi + 2, 0);
  std::fill(dead_.begin() + lo, dead_.begin() + hi + 2, 0);
  for (const Run& r : runs_) {
    if (r.last < lo || r.first > hi) continue;
    const int a = std::max(r.first, lo), b = std::min(r.last, hi);
    const int c = relaxation_->fact_cost(r.fact.var, r.fact.value);
    if (c < 0) {
      ++dead_[a];
      --dead_[b + 1];
    } else {
      sum_[a] += c;
      sum_[b + 1] -= c;
    }
  }
  long long best = kDeadEnd, sum = 0;
  int dead = 0;
  for (int j = lo; j <= hi; ++j) {
    sum += sum_[j];
    dead += dead_[j];
    if (dead == 0) best = std::min(best, sum + suffix_[j]);
  }
  return best;
}

long long KernelDistance::estimate_facts(const std::vector<int>& state, const PartialState& facts) {
  relaxation_->explore(state);
  const int c = relaxation_->facts_cost(facts);
  return c < 0 ? kDeadEnd : c;
}

}  // namespace mars::reactive
