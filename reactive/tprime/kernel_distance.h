// The heuristic the reactive planner's searches steer by: from a state, the cheapest over
// the plan steps j a recovery may rejoin at of (the relaxed h^add cost of the kernel K_j)
// + (the cost of the plan from step j). One relaxed exploration per state serves every
// kernel. A kernel the relaxation cannot reach is truly out of reach, so a state from
// which none can be reached is a dead end and is pruned: searches prove "no recovery"
// without exhausting the space.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "planner/relaxation.h"
#include "reactive/tprime/kernels.h"
#include "reactive/tprime/task_view.h"

namespace mars::reactive {

// The kernels are stored as runs: a fact of K_j is usually in K_{j-1} and K_{j+1} too, so
// K_0 .. K_n are a few runs (fact, first step, last step), and the sums of all kernels
// from one exploration cost O(runs + n), not O(n * |K|).
class KernelDistance {
 public:
  static constexpr long long kDeadEnd = std::numeric_limits<long long>::max();

  // `allowed`: the operators the search may use (per operator of `task`). With
  // CostType::One every action counts 1, the plan from step j included (n - j): the
  // measure of a search that wants a connection first and a cheap one second.
  KernelDistance(const sas::Task& task, const std::vector<char>& allowed,
                 const std::vector<PartialState>& kernels,
                 const std::vector<long long>& suffix_cost,
                 planner::CostType cost_type = planner::CostType::Normal);
  // The same over a T''s task view: the relaxation's unary operators are read off the flat
  // arrays of the allowed operators (no dominance pruning among them, which only saves time:
  // the estimates are the same).
  KernelDistance(const TaskView& task, const std::vector<char>& allowed,
                 const std::vector<PartialState>& kernels,
                 const std::vector<long long>& suffix_cost,
                 planner::CostType cost_type = planner::CostType::Normal);
  ~KernelDistance();

  // The estimate for rejoining at a step in [lo, hi], or kDeadEnd.
  long long estimate(const std::vector<int>& state, int lo, int hi);
  // The relaxed cost of making every fact of `facts` true from `state` with the same
  // operators (h^add), or kDeadEnd: how far a helper is from fluents it is asked for.
  long long estimate_facts(const std::vector<int>& state, const PartialState& facts);

 private:
  struct Run {
    sas::Fact fact;
    int first;  // steps first .. last have the fact in their kernel
    int last;
  };
  void init(const std::vector<PartialState>& kernels, const std::vector<long long>& suffix_cost,
            planner::CostType cost_type, int num_variables);

  sas::Task task_;  // the allowed operators only (built from a sas::Task)
  std::unique_ptr<planner::RelaxationHeuristic> relaxation_;
  std::vector<Run> runs_;
  std::vector<long long> suffix_;  // the plan's cost from each step, in the chosen costs
  std::vector<long long> sum_;     // scratch, per step
  std::vector<int> dead_;          // scratch, per step: kernels with an unreachable fact
};

}  // namespace mars::reactive
