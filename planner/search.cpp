// solve(): maps a SearchConfig onto an engine and a heuristic, and runs it.
#include "planner/search.h"

#include <new>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/progress.h"
#include "planner/anytime_search.h"
#include "planner/eager_search.h"
#include "planner/fallback_search.h"
#include "planner/lazy_search.h"

namespace mars::planner {

namespace {

const char* status_name(SearchStatus status) {
  switch (status) {
    case SearchStatus::Solved:
      return "solved";
    case SearchStatus::Unsolvable:
      return "unsolvable";
    case SearchStatus::Incomplete:
      return "incomplete";
    case SearchStatus::OutOfTime:
      return "out-of-time";
    case SearchStatus::OutOfMemory:
      return "out-of-memory";
  }
  return "?";
}

std::unique_ptr<LandmarkCount> make_landmark_count(const sas::Task& task, CostType cost_type) {
  Timer timer;
  LandmarkGraph graph = find_landmarks(task);
  int disjunctive = 0;
  int by_type[3] = {0, 0, 0};
  for (const Landmark& lm : graph.landmarks) disjunctive += lm.disjunctive;
  for (const LandmarkEdge& e : graph.orderings) ++by_type[static_cast<int>(e.type)];
  progress(
      "landmarks: {} ({} disjunctive), orderings: {} greedy-necessary, {} natural, "
      "{} reasonable, {:.2f}s",
      graph.num_landmarks(), disjunctive, by_type[2], by_type[1], by_type[0], timer.seconds());
  return std::make_unique<LandmarkCount>(task, std::move(graph), cost_type);
}

}  // namespace

nlohmann::json SearchResult::to_json() const {
  nlohmann::json j = {{"status", status_name(status)},
                      {"expanded", statistics.expanded},
                      {"evaluated", statistics.evaluated},
                      {"generated", statistics.generated},
                      {"search_time_s", statistics.search_time_s},
                      {"peak_memory_kb", statistics.peak_memory_bytes / 1024}};
  if (plan) {
    j["plan_length"] = plan->operators.size();
    j["plan_cost"] = plan->cost;
  }
  if (!phases.empty()) {
    j["found_by"] = found_by;
    j["phases"] = phases_to_json(phases);
    j["proven_optimal"] = proven_optimal;
  }
  return j;
}

ResolvedConfig resolve_config(const SearchConfig& config) {
  ResolvedConfig r;
  if (config.optimal) {
    if ((config.search != "default" && config.search != "astar") ||
        (config.heuristic != "default" && config.heuristic != "lmcut"))
      throw UsageError(
          "--optimal is A* with LM-cut; it does not combine with another "
          "--search or --heuristic");
    r.search = "astar";
    r.heuristic = "lmcut";
  } else {
    r.search = config.search == "default" ? "lama" : config.search;
    if (r.search != "astar" && r.search != "wastar" && r.search != "gbfs" &&
        r.search != "lazy-gbfs" && r.search != "lama")
      throw UsageError("unknown search '" + config.search +
                       "' (default, astar, wastar, gbfs, lazy-gbfs, lama)");
    if (config.heuristic == "default")
      r.heuristic = r.search == "astar" ? "lmcut" : "ff";
    else
      r.heuristic = config.heuristic;
  }
  r.weight = r.search == "wastar" ? config.weight : 1;
  r.fallback = config.fallback;
  r.landmark_preferred = config.landmark_preferred && r.search == "lama";
  r.improve = config.improve;
  r.anytime = config.anytime;
  if (r.anytime && r.search != "lama")
    throw UsageError(
        "--anytime runs LAMA's restarts after the default search (lama); it does not combine "
        "with --optimal or another --search");
  if (r.weight < 1) throw UsageError("--weight must be at least 1");
  // Greedy searches ignore action costs for guidance, as lama-first does (plans are still
  // costed by the real costs); A* and weighted A* use them.
  const bool greedy = r.search == "gbfs" || r.search == "lazy-gbfs" || r.search == "lama";
  if (config.cost_type == "default")
    r.cost_type = greedy ? "one" : "normal";
  else
    r.cost_type = config.cost_type;
  parse_cost_type(r.cost_type);
  return r;
}

nlohmann::json ResolvedConfig::to_json() const {
  nlohmann::json j = {{"search", search}, {"heuristic", heuristic}, {"cost_type", cost_type}};
  if (search == "wastar") j["weight"] = weight;
  if (search == "lazy-gbfs" || search == "lama") j["preferred_operators"] = heuristic == "ff";
  if (search == "lama") j["landmarks"] = "rhw-sum";
  if (search == "lazy-gbfs" || search == "lama") {
    j["fallback"] = fallback;
    if (landmark_preferred) j["landmark_preferred_operators"] = true;
  }
  j["improve"] = improve;
  if (anytime) j["anytime"] = true;
  return j;
}

SearchResult solve(const sas::Task& task, const SearchConfig& config, ResourceLimits& limits,
                   const PlanHistory::Listener& on_better) {
  const ResolvedConfig r = resolve_config(config);
  const CostType cost_type = parse_cost_type(r.cost_type);
  SearchResult result;
  PlanHistory history(on_better);
  std::shared_ptr<const LandmarkCount> landmarks;
  try {
    std::unique_ptr<Searcher> engine;
    if (r.search == "lazy-gbfs" || r.search == "lama") {
      if (r.search == "lama") landmarks = make_landmark_count(task, cost_type);
      LazyOptions options;
      options.landmark_preferred = config.landmark_preferred;
      auto make = [&task, &r, cost_type, landmarks, options](bool reverse) {
        LazyOptions o = options;
        o.reverse_successors = reverse;
        return std::make_unique<LazySearch>(task, make_heuristic(r.heuristic, task, cost_type),
                                            landmarks, cost_type, o);
      };
      if (config.fallback)
        engine = std::make_unique<FallbackSearch>(make);
      else
        engine = make(false);
    } else {
      auto heuristic = make_heuristic(r.heuristic, task, cost_type);
      if (r.search == "gbfs")
        engine = std::make_unique<EagerSearch>(task, std::move(heuristic),
                                               EagerSearch::Kind::Greedy, 1, cost_type);
      else
        engine = std::make_unique<EagerSearch>(task, std::move(heuristic), EagerSearch::Kind::AStar,
                                               r.weight, cost_type);
    }
    result = engine->run(limits);
  } catch (const std::bad_alloc&) {
    result = SearchResult{};
    result.status = SearchStatus::OutOfMemory;
    result.statistics.peak_memory_bytes = peak_rss_bytes();
  }
  PlanPhase searched("search");
  searched.search = r.search;
  searched.expanded = result.statistics.expanded;
  history.record(std::move(searched), result.plan);
  if (result.status == SearchStatus::Solved) {
    try {
      if (r.anytime)
        result.proven_optimal = search_anytime(
            task, landmarks, r.improve ? &config.improve_options : nullptr, limits, history);
      else if (r.improve)
        result.proven_optimal =
            improve_within_budget(task, landmarks, config.improve_options, limits, history);
    } catch (const std::bad_alloc&) {
      progress("out of memory after the first plan: the best plan so far is the answer");
    }
    result.plan = history.best;
  }
  result.phases = history.phases;
  result.found_by = history.found_by;
  return result;
}

}  // namespace mars::planner
