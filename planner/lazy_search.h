// Lazy (deferred-evaluation) best-first search with preferred operators, as in LAMA: a
// queued entry is (parent, operator), keyed by the parent's h (greedy) or by the child's g
// plus W times the parent's h (weighted A*, ties by h); a state is built and evaluated
// only when its entry comes out. Two queues alternate (all successors,
// preferred successors only); whenever h improves, the preferred queue gets a boost of
// extra turns. With the landmark sum (lama-first's second heuristic) there are four
// queues: by h and by the landmark sum, each with a preferred-only twin (preferred
// operators come from h, as in lama-first). Ties: FIFO. Closed states are reopened only
// when asked (LAMA's weighted A* iterations), and a cost bound prunes every path that
// costs as much as the best plan known (LAMA's restarts).
#pragma once

#include <limits>
#include <memory>

#include "planner/landmarks.h"
#include "planner/open_list.h"
#include "planner/search_engine.h"

namespace mars::planner {

struct LazyOptions {
  bool use_preferred = true;        // the heuristic's preferred operators (FF's)
  bool landmark_preferred = false;  // also operators that reach a future landmark
  // Queue each state's successors in the reverse of the successor generator's order: the
  // same search with other tie-breaking, for the fallback when a search stalls.
  bool reverse_successors = false;
  int boost = 1000;
  // 0: greedy, by h; W >= 1: weighted A*, by g + W * h (g in the search's cost type).
  int weight = 0;
  bool reopen_closed = false;
  // Paths whose real cost (the task's action costs) reaches this are pruned.
  long long bound = std::numeric_limits<long long>::max();
};

class LazySearch final : public SearchEngine {
 public:
  // `landmarks` may be null (h alone); it is only read, so searches can share it.
  LazySearch(const sas::Task& task, std::unique_ptr<Heuristic> heuristic,
             std::shared_ptr<const LandmarkCount> landmarks, CostType cost_type,
             const LazyOptions& options = {});
  StepStatus step() override;
  std::string progress_line() const override;
  // Evaluations since a heuristic last reached a new best value (or since the start).
  long long evaluations_since_progress() const { return stats_.evaluated - evaluated_at_progress_; }
  long long evaluated_at_progress() const { return evaluated_at_progress_; }

 private:
  struct Entry {
    StateId parent = -1;
    int op = -1;
  };
  // One queue of the alternation: greedy by h in buckets, or by (g + W * h, h) in a heap.
  class Queue {
   public:
    bool empty() const { return by_h_.empty() && by_f_.empty(); }
    void push(int weight, int g, int h, const Entry& entry) {
      if (weight == 0)
        by_h_.push(h, entry);
      else
        by_f_.push(static_cast<long long>(g) + static_cast<long long>(weight) * h, h, entry);
    }
    Entry pop() { return by_f_.empty() ? by_h_.pop() : by_f_.pop(); }

   private:
    BucketOpenList<Entry> by_h_;
    HeapOpenList<Entry> by_f_;
  };
  long long& real_g(StateId id);
  // Expands `id` (already evaluated, unpacked in values_): queues its successors.
  void expand(StateId id, int h, int h_landmarks);
  // The landmark heuristic's past/future bitsets of `id` (grows the array as needed).
  std::uint64_t* landmark_data(StateId id);

  std::unique_ptr<Heuristic> heuristic_;
  LazyOptions options_;
  bool started_ = false;
  std::shared_ptr<const LandmarkCount> landmarks_;
  // 0: all by h, 1: preferred by h, 2: all by landmarks, 3: preferred by landmarks
  // (Fast Downward's order, which decides ties between queues with equal turns).
  Queue queues_[4];
  long long priority_[4] = {0, 0, 0, 0};
  std::vector<std::uint64_t> landmark_data_;  // landmark bitsets, 2 * words() per state
  std::vector<int> values_;
  std::vector<int> applicable_;
  std::vector<char> is_preferred_;
  std::vector<int> marked_;        // operators marked in is_preferred_
  std::vector<long long> real_g_;  // per state, the task's costs; kept only under a bound
  bool bounded_ = false;
  int best_h_ = -1;
  int best_landmarks_ = -1;
  long long evaluated_at_progress_ = 0;
};

}  // namespace mars::planner
