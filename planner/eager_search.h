// Eager best-first search: each generated state is evaluated at once and queued by
// f = g + w*h (A*: w = 1; weighted A*: w > 1) or by h alone (greedy). Ties: lower h
// first, then FIFO. A* and weighted A* reopen closed states reached more cheaply, so A*
// stays optimal with an admissible but inconsistent heuristic (LM-cut).
#pragma once

#include <memory>

#include "planner/open_list.h"
#include "planner/search_engine.h"

namespace mars::planner {

class EagerSearch final : public SearchEngine {
 public:
  enum class Kind { AStar, Greedy };
  // Kind::AStar with weight > 1 is weighted A*.
  EagerSearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic, Kind kind, int weight,
              CostType cost_type);
  StepStatus step() override;
  std::string progress_line() const override;

 private:
  struct Entry {
    StateId id;
    int g;
  };
  void push(StateId id, int g, int h);

  std::unique_ptr<Heuristic> heuristic_;
  Kind kind_;
  int weight_;
  bool started_ = false;
  HeapOpenList<Entry> open_;
  std::vector<int> values_;
  std::vector<int> child_values_;
  std::vector<int> applicable_;
  long long f_bound_ = 0;
  int best_h_ = -1;
};

}  // namespace mars::planner
