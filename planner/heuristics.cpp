// The simple heuristics (blind, goal count), cost adaptation and the name -> heuristic table.
#include <algorithm>

#include "core/error.h"
#include "planner/heuristic.h"
#include "planner/lmcut.h"
#include "planner/relaxation.h"

namespace mars::planner {

int adapted_cost(const sas::Operator& op, CostType type) {
  switch (type) {
    case CostType::Normal:
      return op.cost;
    case CostType::One:
      return 1;
    case CostType::PlusOne:
      return op.cost + 1;
  }
  return op.cost;
}

CostType parse_cost_type(const std::string& name) {
  if (name == "normal") return CostType::Normal;
  if (name == "one") return CostType::One;
  if (name == "plusone") return CostType::PlusOne;
  throw UsageError("unknown cost type '" + name + "' (normal, one, plusone)");
}

namespace {

bool is_goal(const sas::Task& task, const std::vector<int>& state) {
  for (const sas::Fact& g : task.goal)
    if (state[g.var] != g.value) return false;
  return true;
}

// 0 in goal states, else the cheapest operator cost (admissible, as FD's blind).
class BlindHeuristic final : public Heuristic {
 public:
  BlindHeuristic(const sas::Task& task, CostType cost_type) : task_(task) {
    for (const sas::Operator& op : task.operators)
      min_cost_ = std::min(min_cost_, adapted_cost(op, cost_type));
    if (task.operators.empty()) min_cost_ = 0;
  }
  int evaluate(const std::vector<int>& state) override {
    return is_goal(task_, state) ? 0 : min_cost_;
  }
  std::string name() const override { return "blind"; }

 private:
  const sas::Task& task_;
  int min_cost_ = std::numeric_limits<int>::max();
};

class GoalCountHeuristic final : public Heuristic {
 public:
  explicit GoalCountHeuristic(const sas::Task& task) : task_(task) {}
  int evaluate(const std::vector<int>& state) override {
    int count = 0;
    for (const sas::Fact& g : task_.goal)
      if (state[g.var] != g.value) ++count;
    return count;
  }
  std::string name() const override { return "goalcount"; }

 private:
  const sas::Task& task_;
};

}  // namespace

std::unique_ptr<Heuristic> make_heuristic(const std::string& name, const sas::Task& task,
                                          CostType cost_type) {
  if (name == "blind") return std::make_unique<BlindHeuristic>(task, cost_type);
  if (name == "goalcount") return std::make_unique<GoalCountHeuristic>(task);
  if (name == "hmax")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxedCombine::Max);
  if (name == "hadd")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxedCombine::Add);
  if (name == "ff")
    return std::make_unique<RelaxationHeuristic>(task, cost_type, RelaxedCombine::FF);
  if (name == "lmcut") return std::make_unique<LmCutHeuristic>(task, cost_type);
  throw UsageError("unknown heuristic '" + name + "' (blind, goalcount, hmax, hadd, ff, lmcut)");
}

}  // namespace mars::planner
