#include "planner/fallback_search.h"

#include <fmt/format.h>

#include "core/progress.h"

namespace mars::planner {

FallbackSearch::FallbackSearch(Factory make) : make_(std::move(make)) {
  searches_.push_back(make_(false));
  evaluated_at_start_.push_back(0);
}

StepStatus FallbackSearch::step() {
  if (searches_.size() == 1) {
    const LazySearch& first = *searches_[0];
    if (first.evaluations_since_progress() > std::max(kMinStall, first.evaluated_at_progress())) {
      progress(
          "no progress in {} evaluations: a second search with the successors in the "
          "other order takes turns",
          first.evaluations_since_progress());
      searches_.push_back(make_(true));
      evaluated_at_start_.push_back(0);
      evaluated_at_start_[0] = first.statistics().evaluated;
    }
  }
  // The search that has had fewer evaluations since they began to share goes next.
  std::size_t next = 0;
  for (std::size_t i = 1; i < searches_.size(); ++i)
    if (searches_[i]->statistics().evaluated - evaluated_at_start_[i] <
        searches_[next]->statistics().evaluated - evaluated_at_start_[next])
      next = i;
  const StepStatus status = searches_[next]->step();
  if (status == StepStatus::Solved) solved_ = static_cast<int>(next);
  // A failed search explored all it could reach: the other would find nothing either.
  return status;
}

std::string FallbackSearch::progress_line() const {
  if (searches_.size() == 1) return searches_[0]->progress_line();
  return fmt::format("{}; other order: {}", searches_[0]->progress_line(),
                     searches_[1]->progress_line());
}

SearchStatistics FallbackSearch::statistics() const {
  SearchStatistics total;
  for (const auto& search : searches_) {
    const SearchStatistics s = search->statistics();
    total.expanded += s.expanded;
    total.evaluated += s.evaluated;
    total.generated += s.generated;
  }
  return total;
}

const std::optional<Plan>& FallbackSearch::plan() const {
  static const std::optional<Plan> none;
  return solved_ >= 0 ? searches_[solved_]->plan() : none;
}

}  // namespace mars::planner
