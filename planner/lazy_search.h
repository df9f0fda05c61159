// Lazy (deferred-evaluation) greedy best-first search with preferred operators, as in
// LAMA: a queued entry is (parent, operator), keyed by the parent's h; a state is built
// and evaluated only when its entry comes out. Two queues alternate (all successors,
// preferred successors only); whenever h improves, the preferred queue gets a boost of
// extra turns. Ties: FIFO. Closed states are not reopened.
#pragma once

#include <memory>

#include "planner/open_list.h"
#include "planner/search_engine.h"

namespace mars::planner {

class LazySearch final : public SearchEngine {
 public:
  LazySearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic, CostType cost_type,
             bool use_preferred, int boost = 1000);
  StepStatus step() override;

 private:
  struct Entry {
    StateId parent;
    int op;
  };
  // Expands `id` (already evaluated, unpacked in values_): queues its successors.
  void expand(StateId id, int h);
  std::string progress_line() const override;

  std::unique_ptr<Heuristic> heuristic_;
  bool use_preferred_;
  int boost_;
  bool started_ = false;
  BucketOpenList<Entry> all_;
  BucketOpenList<Entry> preferred_;
  long long priority_all_ = 0;
  long long priority_preferred_ = 0;
  std::vector<int> values_;
  std::vector<int> applicable_;
  std::vector<char> is_preferred_;
  int best_h_ = -1;
};

}  // namespace mars::planner
