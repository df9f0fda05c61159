// LM-cut (Helmert & Domshlak 2009): an admissible heuristic that repeatedly finds a cut
// of operators every relaxed plan must use, charges its cheapest cost and subtracts it,
// over h^max with an incremental update after each cut. Conditional effects are relaxed
// by dropping their conditions (more effects, same preconditions: still admissible).
#pragma once

#include <cstdint>
#include <vector>

#include "planner/heuristic.h"
#include "planner/monotone_queue.h"

namespace mars::planner {

class LmCutHeuristic final : public Heuristic {
 public:
  LmCutHeuristic(const sas::Task& task, CostType cost_type);
  int evaluate(const std::vector<int>& state) override;
  std::string name() const override { return "lmcut"; }

 private:
  struct RelaxedOperator {
    int pre_begin = 0, pre_end = 0;  // into preconditions_
    int eff_begin = 0, eff_end = 0;  // into effects_
    int base_cost = 0;
    int cost = 0;
    int unsatisfied = 0;
    int supporter = -1;
    int supporter_cost = 0;
  };
  enum class Zone : std::uint8_t { None, BeforeGoal, Goal };

  void first_exploration(const std::vector<int>& state);
  void second_exploration(const std::vector<int>& cut);
  void update_supporter(int op);
  void link_supported(int op, int prop);
  void unlink_supported(int op, int prop);
  void enqueue(int prop, int cost);
  void mark_goal_zone();
  void find_cut(const std::vector<int>& state, std::vector<int>& cut);

  std::vector<int> offsets_;
  int init_prop_ = 0;  // the artificial precondition of operators without any
  int goal_prop_ = 0;  // reached by the artificial goal operator
  std::vector<RelaxedOperator> ops_;
  std::vector<int> preconditions_;
  std::vector<int> effects_;
  std::vector<int> pre_of_begin_, pre_of_;  // CSR: prop -> operators it is a precondition of
  std::vector<int> eff_of_begin_, eff_of_;  // CSR: prop -> operators achieving it
  // per evaluation
  std::vector<int> prop_cost_;  // -1: unreached
  // The operators each fact is the h^max supporter of, as doubly linked lists over
  // operator ids: the cut search visits these instead of all precondition-of entries.
  std::vector<int> supported_head_, supported_next_, supported_prev_;
  std::vector<Zone> zone_;
  MonotoneQueue queue_;
  std::vector<int> stack_;
  std::vector<int> cut_;
  std::vector<std::uint32_t> into_goal_zone_;  // == round_: an effect in the goal zone
  std::uint32_t round_ = 0;
};

}  // namespace mars::planner
