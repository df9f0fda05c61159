#include "reactive/tprime/kernel_distance.h"

#include <algorithm>

namespace mars::reactive {

namespace {

int cost_of(int cost, planner::CostType type) {
  switch (type) {
    case planner::CostType::One:
      return 1;
    case planner::CostType::PlusOne:
      return cost + 1;
    case planner::CostType::Normal:
      break;
  }
  return cost;
}

// The relaxation's unary operators of the allowed operators, from the flat arrays: one per
// effect, its preconditions the operator's and the effect's conditions (as the relaxation
// builds them from a sas::Task, without its pruning of dominated ones).
planner::RelaxationHeuristic::Arrays unary_operators(const TaskView& task,
                                                     const std::vector<char>& allowed,
                                                     planner::CostType cost_type) {
  planner::RelaxationHeuristic::Arrays out;
  out.num_operators = task.num_operators();
  for (int var = 0; var < task.num_variables(); ++var) out.offsets.push_back(task.first_value(var));
  out.offsets.push_back(task.num_values());
  std::vector<sas::Fact> facts;
  for (int op = 0; op < task.num_operators(); ++op) {
    if (!allowed[op]) continue;
    const std::span<const sas::Fact> pre = task.preconditions(op);
    const int cost = cost_of(task.cost(op), cost_type);
    for (const EffectRecord& effect : task.effects(op)) {
      const std::span<const sas::Fact> conditions = task.conditions(effect);
      facts.assign(pre.begin(), pre.end());
      if (!conditions.empty()) {
        facts.insert(facts.end(), conditions.begin(), conditions.end());
        std::sort(facts.begin(), facts.end());
        facts.erase(std::unique(facts.begin(), facts.end()), facts.end());
      }
      bool skip = false;  // a condition contradicting a precondition, or an effect already held
      for (std::size_t i = 0; i < facts.size() && !skip; ++i)
        skip = (i > 0 && facts[i].var == facts[i - 1].var) ||
               (facts[i].var == effect.var && facts[i].value == effect.value);
      if (skip) continue;
      planner::RelaxationHeuristic::UnaryOperator unary;
      unary.pre_begin = static_cast<int>(out.preconditions.size());
      for (const sas::Fact& f : facts) out.preconditions.push_back(out.offsets[f.var] + f.value);
      unary.pre_end = static_cast<int>(out.preconditions.size());
      unary.effect = out.offsets[effect.var] + effect.value;
      unary.base_cost = cost;
      unary.op = op;
      out.unary.push_back(unary);
    }
  }
  for (const sas::Fact& g : task.goal()) out.goals.push_back(out.offsets[g.var] + g.value);
  return out;
}

}  // namespace

KernelDistance::KernelDistance(const TaskView& task, const std::vector<char>& allowed,
                               const std::vector<PartialState>& kernels,
                               const std::vector<long long>& suffix_cost,
                               planner::CostType cost_type) {
  init(kernels, suffix_cost, cost_type, task.num_variables());
  relaxation_ = std::make_unique<planner::RelaxationHeuristic>(
      unary_operators(task, allowed, cost_type), planner::RelaxedCombine::Add);
}

KernelDistance::KernelDistance(const sas::Task& task, const std::vector<char>& allowed,
                               const std::vector<PartialState>& kernels,
                               const std::vector<long long>& suffix_cost,
                               planner::CostType cost_type) {
  init(kernels, suffix_cost, cost_type, task.num_variables());
  task_.use_metric = task.use_metric;
  task_.variables = task.variables;
  task_.initial_state = task.initial_state;
  task_.goal = task.goal;
  for (int op = 0; op < task.num_operators(); ++op)
    if (allowed[op]) task_.operators.push_back(task.operators[op]);
  relaxation_ = std::make_unique<planner::RelaxationHeuristic>(task_, cost_type,
                                                               planner::RelaxedCombine::Add);
}

void KernelDistance::init(const std::vector<PartialState>& kernels,
                          const std::vector<long long>& suffix_cost, planner::CostType cost_type,
                          int num_variables) {
  const int n = static_cast<int>(suffix_cost.size()) - 1;
  for (int j = 0; j <= n; ++j)
    suffix_.push_back(cost_type == planner::CostType::One ? n - j : suffix_cost[j]);
  // Runs: a fact continues its run when the previous kernel had it too.
  std::vector<int> open_run(num_variables, -1);  // per variable: run of K_{j-1}
  for (int j = 0; j < static_cast<int>(kernels.size()); ++j) {
    std::vector<int> next_open(num_variables, -1);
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
