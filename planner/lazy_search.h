// Lazy (deferred-evaluation) greedy best-first search with preferred operators, as in
// LAMA: a queued entry is (parent, operator), keyed by the parent's h; a state is built
// and evaluated only when its entry comes out. Two queues alternate (all successors,
// preferred successors only); whenever h improves, the preferred queue gets a boost of
// extra turns. With a landmark count (lama-first's second heuristic) there are four
// queues: by h and by the landmark count, each with a preferred-only twin (preferred
// operators come from h). Ties: FIFO. Closed states are not reopened.
#pragma once

#include <memory>

#include "planner/landmarks.h"
#include "planner/open_list.h"
#include "planner/search_engine.h"

namespace mars::planner {

class LazySearch final : public SearchEngine {
 public:
  // `landmarks` may be null (h alone).
  LazySearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic,
             std::unique_ptr<LandmarkCount> landmarks, CostType cost_type, bool use_preferred,
             int boost = 1000);
  StepStatus step() override;

 private:
  struct Entry {
    StateId parent;
    int op;
  };
  // Expands `id` (already evaluated, unpacked in values_): queues its successors.
  void expand(StateId id, int h, int h_landmarks);
  std::uint64_t* accepted(StateId id);
  std::string progress_line() const override;

  std::unique_ptr<Heuristic> heuristic_;
  bool use_preferred_;
  int boost_;
  bool started_ = false;
  std::unique_ptr<LandmarkCount> landmarks_;
  // 0: all by h, 1: all by landmarks, 2: preferred by h, 3: preferred by landmarks.
  BucketOpenList<Entry> queues_[4];
  long long priority_[4] = {0, 0, 0, 0};
  std::vector<std::uint64_t> accepted_;  // landmark bitsets, words() per state
  std::vector<int> values_;
  std::vector<int> applicable_;
  std::vector<char> is_preferred_;
  int best_h_ = -1;
  int best_landmarks_ = -1;
};

}  // namespace mars::planner
