#include "reactive/kernel_distance.h"

namespace mars::reactive {

KernelDistance::KernelDistance(const sas::Task& task, const std::vector<char>& allowed,
                               const std::vector<PartialState>& kernels,
                               const std::vector<long long>& suffix_cost)
    : kernels_(kernels), suffix_cost_(suffix_cost) {
  task_.use_metric = task.use_metric;
  task_.variables = task.variables;
  task_.initial_state = task.initial_state;
  task_.goal = task.goal;
  for (int op = 0; op < task.num_operators(); ++op)
    if (allowed[op]) task_.operators.push_back(task.operators[op]);
  relaxation_ = std::make_unique<planner::RelaxationHeuristic>(task_, planner::CostType::Normal,
                                                               planner::RelaxedCombine::Add);
}

KernelDistance::~KernelDistance() = default;

long long KernelDistance::estimate(const std::vector<int>& state, int lo, int hi) {
  relaxation_->explore_all(state);
  long long best = kDeadEnd;
  for (int j = lo; j <= hi; ++j) {
    long long sum = suffix_cost_[j];
    if (sum >= best) continue;
    for (const sas::Fact& f : kernels_[j]) {
      const int c = relaxation_->fact_cost(f.var, f.value);
      if (c < 0) {
        sum = kDeadEnd;
        break;
      }
      sum += c;
      if (sum >= best) break;
    }
    if (sum < best) best = sum;
  }
  return best;
}

}  // namespace mars::reactive
