// The planner's entry point: solve a SAS+ task with a named configuration under resource
// limits. The reactive planner calls this too (online repair, replanning), with a task
// whose initial state is the observed state.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "core/limits.h"
#include "planner/plan.h"
#include "planner/plan_history.h"
#include "planner/plan_improvement.h"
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
  // After each search: action elimination and plan-neighbourhood search.
  bool improve = false;
  ImproveOptions improve_options;
  // lama: LAMA's restarts after the first plan, until the time limit or until the plan
  // is proven optimal (planner/anytime_search.h).
  bool anytime = false;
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
  bool improve = false;
  bool anytime = false;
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
  SearchStatistics statistics;  // of the first search
  // With improvement or restarts (solve()): each phase, which one found the plan, and
  // whether it is proven optimal (PlanHistory).
  std::vector<PlanPhase> phases;
  std::string found_by;
  bool proven_optimal = false;
  nlohmann::json to_json() const;  // status and statistics, for plan.json "search"
};

// The configured search, then the improvement and restarts it asks for. The result's
// plan is the best found; a limit that stops the work after a plan was found still
// leaves the status Solved. `on_better` hears of every better plan as it is found
// (before solve() returns). Throws UsageError for an unknown search or heuristic name.
SearchResult solve(const sas::Task& task, const SearchConfig& config, ResourceLimits& limits,
                   const PlanHistory::Listener& on_better = {});

}  // namespace mars::planner
