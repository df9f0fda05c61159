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
#include "reactive/kernels.h"

namespace mars::reactive {

class KernelDistance {
 public:
  static constexpr long long kDeadEnd = std::numeric_limits<long long>::max();

  // `allowed`: the operators the search may use (per operator of `task`).
  KernelDistance(const sas::Task& task, const std::vector<char>& allowed,
                 const std::vector<PartialState>& kernels, const std::vector<long long>& suffix_cost);
  ~KernelDistance();

  // The estimate for rejoining at a step in [lo, hi], or kDeadEnd.
  long long estimate(const std::vector<int>& state, int lo, int hi);

 private:
  sas::Task task_;  // the allowed operators only
  std::unique_ptr<planner::RelaxationHeuristic> relaxation_;
  const std::vector<PartialState>& kernels_;
  const std::vector<long long>& suffix_cost_;
};

}  // namespace mars::reactive
