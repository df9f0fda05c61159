// The fallback for a search that stalls. Greedy search on a plateau is at the mercy of
// tie-breaking: the same configuration with the successors queued in the other order
// solves depot p06 in 32 160 expansions where the first order has not after 1.6 million,
// and tidybot p03 in 840 where it is stuck at 13 000. So once the first search has gone
// as many evaluations without a new best heuristic value as it needed to reach its last
// one (and at least kMinStall), a second one with the reversed successor order starts,
// and the two take turns by evaluations until one of them finishes.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "planner/lazy_search.h"

namespace mars::planner {

class FallbackSearch final : public Searcher {
 public:
  static constexpr long long kMinStall = 1000;
  // Makes the search with the given successor order.
  using Factory = std::function<std::unique_ptr<LazySearch>(bool reverse_successors)>;
  explicit FallbackSearch(Factory make);

  StepStatus step() override;
  std::string progress_line() const override;
  SearchStatistics statistics() const override;
  const std::optional<Plan>& plan() const override;

 private:
  Factory make_;
  std::vector<std::unique_ptr<LazySearch>> searches_;
  std::vector<long long> evaluated_at_start_;  // per search: evaluations before it shared
  int solved_ = -1;
};

}  // namespace mars::planner
