// The heuristic interface the search engines evaluate states with, and the cost
// adaptation (as Fast Downward's cost_type) that lets a satisficing search ignore or
// soften action costs while plans are still costed by the real ones.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sas/task.h"

namespace mars::planner {

// normal: the task's costs; one: every operator costs 1; plusone: cost + 1 (keeps
// zero-cost operators from looking free).
enum class CostType { Normal, One, PlusOne };

int adapted_cost(const sas::Operator& op, CostType type);
CostType parse_cost_type(const std::string& name);  // throws UsageError

class Heuristic {
 public:
  static constexpr int kDeadEnd = std::numeric_limits<int>::max();

  virtual ~Heuristic() = default;
  // h(state) for one value per variable, or kDeadEnd when the goal is unreachable from it
  // (every heuristic here is safe: kDeadEnd is never claimed for a solvable state).
  virtual int evaluate(const std::vector<int>& state) = 0;
  // Preferred operators of the last evaluated state (empty if none are computed).
  virtual bool computes_preferred() const { return false; }
  const std::vector<int>& preferred_operators() const { return preferred_; }
  virtual std::string name() const = 0;

 protected:
  std::vector<int> preferred_;
};

// "blind", "goalcount", "hmax", "hadd", "ff", "lmcut"; throws UsageError for others.
std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const sas::Task& task,
                                          CostType cost_type);

}  // namespace mars::planner
