// Delete-relaxation heuristics over unary operators (one per operator effect, with the
// effect's conditions added to the preconditions, as Fast Downward does for conditional
// effects): h^max, h^add and h^FF with preferred operators. One Dijkstra-style
// exploration over flat arrays, reused between evaluations.
#pragma once

#include <cstdint>
#include <vector>

#include "planner/heuristic.h"
#include "planner/monotone_queue.h"

namespace mars::planner {

enum class RelaxedCombine { Max, Add, FF };

class RelaxationHeuristic final : public Heuristic {
 public:
  struct UnaryOperator {
    int pre_begin = 0;  // into preconditions
    int pre_end = 0;
    int effect = 0;  // proposition id
    int base_cost = 0;
    int op = 0;  // the task operator it comes from
  };
  // The unary operators as flat arrays: what the constructor from a task builds, or what a
  // caller with the task in another form (the flat arrays of a mapped T') gives.
  struct Arrays {
    std::vector<int> offsets;  // per variable its first proposition, then their count
    std::vector<UnaryOperator> unary;
    std::vector<int> preconditions;  // proposition ids
    std::vector<int> goals;          // proposition ids
    int num_operators = 0;
  };

  RelaxationHeuristic(const sas::Task& task, CostType cost_type, RelaxedCombine combine);
  RelaxationHeuristic(Arrays arrays, RelaxedCombine combine);
  int evaluate(const std::vector<int>& state) override;
  bool computes_preferred() const override { return combine_ == RelaxedCombine::FF; }
  std::string name() const override;

  // For distances to other targets than the goal: explore(state) runs the whole relaxed
  // exploration from `state` (evaluate() stops once the goals are settled); then
  // fact_cost() is a fact's h^max (Max) or h^add (Add, FF) cost and facts_cost() the cost
  // of a set of facts combined the same way (max, or sum); -1 when unreachable.
  void explore(const std::vector<int>& state) { explore(state, false); }
  int fact_cost(int var, int value) const { return props_[prop(var, value)].cost; }
  int facts_cost(const std::vector<sas::Fact>& facts) const;

 private:
  struct Proposition {
    int cost = -1;        // -1: not reached
    int reached_by = -1;  // unary operator, for the relaxed plan
    bool marked = false;
  };

  int prop(int var, int value) const { return offsets_[var] + value; }
  // Stops once every goal fact is settled when `stop_at_goals`.
  void explore(const std::vector<int>& state, bool stop_at_goals);
  void mark_relaxed_plan(int goal);
  void push(int cost, int prop);

  static Arrays unary_of(const sas::Task& task, CostType cost_type);

  int num_variables_ = 0;
  RelaxedCombine combine_;
  std::vector<int> offsets_;
  std::vector<UnaryOperator> unary_;
  std::vector<int> preconditions_;          // proposition ids
  std::vector<int> precondition_of_begin_;  // CSR: prop -> unary operators
  std::vector<int> precondition_of_;
  std::vector<int> no_precondition_ops_;
  std::vector<int> goals_;
  // per evaluation
  std::vector<Proposition> props_;
  // What the exploration touches per unary operator, in one place (one cache line
  // visit); reset from hot_init_ by one copy.
  struct Hot {
    int unsatisfied;
    int cost;
    int effect;
    int base_cost;
  };
  std::vector<Hot> hot_init_;
  std::vector<Hot> hot_;
  MonotoneQueue queue_;
  std::vector<char> goal_flags_;
  std::vector<int> stack_;
  std::vector<char> op_in_plan_;
  std::vector<int> plan_ops_;
  int ff_cost_ = 0;
};

}  // namespace mars::planner
