// The planner's entry point: solve a SAS+ task with a named configuration under resource
// limits. The reactive planner calls this too (online repair, replanning), with a task
// whose initial state is the observed state.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "core/limits.h"
#include "planner/plan.h"
#include "sas/task.h"

namespace mars::planner {

struct SearchConfig {
  // "default" (= "lama": lazy greedy alternating FF and the landmark sum over RHW
  // landmarks, FF's preferred operators, as lama-first), "lazy-gbfs" (the same with FF
  // alone), "gbfs" (eager greedy), "astar", "wastar".
  std::string search = "default";
  std::string heuristic = "default";  // "blind", "goalcount", "hmax", "hadd", "ff", "lmcut"
  int weight = 1;                     // for weighted A*
  bool optimal = false;               // A* with LM-cut
  std::string cost_type = "default";  // "normal", "one", "plusone"; default: one for greedy
                                      // searches (as lama-first), normal for A*
  // lazy-gbfs and lama: when the search stalls, a second one with the other successor
  // order takes turns with it (see planner/fallback_search.h).
  bool fallback = true;
  // lama: operators that reach a future landmark are preferred too (beside FF's).
  bool landmark_preferred = false;
};

// A SearchConfig with every "default" replaced by what it means. Throws UsageError for an
// unknown search or heuristic name.
struct ResolvedConfig {
  std::string search;
  std::string heuristic;
  int weight = 1;
  std::string cost_type;
  bool fallback = true;
  bool landmark_preferred = false;
  nlohmann::json to_json() const;
};
ResolvedConfig resolve_config(const SearchConfig& config);

enum class SearchStatus { Solved, Unsolvable, Incomplete, OutOfTime, OutOfMemory };

struct SearchStatistics {
  long long expanded = 0;
  long long evaluated = 0;
  long long generated = 0;
  double search_time_s = 0;
  std::size_t peak_memory_bytes = 0;
};

struct SearchResult {
  SearchStatus status = SearchStatus::Incomplete;
  std::optional<Plan> plan;
  SearchStatistics statistics;
  nlohmann::json to_json() const;  // status and statistics, for plan.json "search"
};

// Throws UsageError for an unknown search or heuristic name.
SearchResult solve(const sas::Task& task, const SearchConfig& config, ResourceLimits& limits);

}  // namespace mars::planner
