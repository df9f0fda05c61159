#include "planner/temporal/temporal_solve.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/progress.h"
#include "planner/sub_limits.h"
#include "planner/temporal/action_elimination.h"
#include "planner/temporal/compressed_task.h"
#include "planner/temporal/plan_check.h"
#include "planner/temporal/reorder.h"
#include "planner/temporal/snap_compilation.h"
#include "planner/temporal/snap_search.h"
#include "planner/temporal/temporal_heuristic.h"

namespace mars::planner::temporal {
namespace {

// The improvement's CPU budget by default: this, or as long as finding the plan took.
constexpr double kMinImproveTime = 5.0;

std::string status_text(SearchStatus status) {
  SearchResult r;
  r.status = status;
  return r.to_json()["status"].get<std::string>();
}

SearchStatus status_of(LimitHit hit) {
  return hit == LimitHit::Memory ? SearchStatus::OutOfMemory : SearchStatus::OutOfTime;
}

// Plans as they are found, the best kept, each phase recorded.
class Incumbent {
 public:
  Incumbent(const SnapActions& snaps, double epsilon, const std::vector<int>* owner)
      : snaps_(snaps), epsilon_(epsilon), owner_(owner) {}

  // Schedules `sequence` and checks it; a plan that fails the check (rounding the times can
  // bring interfering happenings too close) is scheduled again with wider separations.
  std::optional<TemporalPlan> make_plan(const std::vector<int>& sequence) const {
    const double round_to = time_resolution(epsilon_);
    for (const double separation : {epsilon_, epsilon_ + round_to, 2 * epsilon_ + round_to}) {
      std::optional<TemporalPlan> plan = schedule(snaps_, sequence, separation, round_to, owner_);
      if (!plan) return std::nullopt;
      plan->epsilon = epsilon_;
      const PlanCheck check = check_plan(snaps_, *plan);
      if (check.valid) return plan;
      verbose("schedule with separation {} fails the check at {}: {}", separation, check.time,
              check.reason);
    }
    return std::nullopt;
  }

  // Records a phase; returns whether its plan is the best so far.
  bool record(const std::string& phase, const std::optional<TemporalPlan>& plan,
              nlohmann::json detail = nlohmann::json::object()) {
    bool better = false;
    if (plan && (!best_ || plan->makespan < best_->makespan - 1e-9 ||
                 (plan->makespan <= best_->makespan + 1e-9 &&
                  plan->num_actions() < best_->num_actions()))) {
      best_ = plan;
      found_by_ = phase;
      better = true;
    }
    detail["phase"] = phase;
    detail["makespan"] = plan ? nlohmann::json(plan->makespan) : nlohmann::json(nullptr);
    if (plan) detail["actions"] = plan->num_actions();
    detail["best_makespan"] = best_ ? nlohmann::json(best_->makespan) : nlohmann::json(nullptr);
    detail["time_s"] = timer_.seconds();
    phases_.push_back(std::move(detail));
    if (better)
      progress("{}: {} actions, makespan {:.3f}", phase, plan->num_actions(), plan->makespan);
    return better;
  }

  const std::optional<TemporalPlan>& best() const { return best_; }
  const std::string& found_by() const { return found_by_; }
  nlohmann::json& phases() { return phases_; }

 private:
  const SnapActions& snaps_;
  double epsilon_;
  const std::vector<int>* owner_;
  Timer timer_;
  std::optional<TemporalPlan> best_;
  std::string found_by_;
  nlohmann::json phases_ = nlohmann::json::array();
};

void add_statistics(SearchStatistics& total, const SnapSearchResult& r) {
  total.expanded += r.expanded;
  total.evaluated += r.evaluated;
  total.generated += r.generated;
  total.search_time_s += r.seconds;
}

nlohmann::json snap_detail(const SnapSearchResult& r) {
  return {{"expanded", r.expanded},
          {"evaluated", r.evaluated},
          {"pruned_by_network", r.stn_pruned},
          {"pruned_by_bound", r.bound_pruned},
          {"search_time_s", r.seconds}};
}

// Half of a budget's rest: of the CPU budget `cpu_left` (cpu), or of the time limit `limit`
// (none without one).
std::optional<double> half_left(std::optional<double> left, const ResourceLimits& limits,
                                bool cpu = false) {
  if (!left) return std::nullopt;
  if (cpu) return *left / 2;
  return std::max(0.0, *left - limits.elapsed_seconds()) / 2;
}

// Improves the incumbent's plan in the budget of `limits`.
// `compressed_plans`: false when the compressed task is known to have none (the actions must
// overlap), so that no bounded search looks for one.
void improve(const SnapActions& snaps, TemporalHeuristic& heuristic, const TemporalConfig& config,
             ResourceLimits& limits, Incumbent& incumbent, SearchStatistics& statistics,
             bool compressed_plans) {
  const std::vector<int>* owner = config.owner.empty() ? nullptr : &config.owner;
  // The best plan without the actions it can do without, then in a shorter order.
  auto polish = [&] {
    const TemporalPlan eliminated = eliminate_actions(snaps, *incumbent.best(), limits, owner);
    incumbent.record("action-elimination", incumbent.make_plan(eliminated.snaps));
    const TemporalPlan reordered = reorder_actions(snaps, *incumbent.best(), limits, owner);
    incumbent.record("reordering", incumbent.make_plan(reordered.snaps));
  };
  polish();
  // Searches bounded by the best makespan, each plan they find shorter, one kind after the
  // other, each kept while it finds shorter plans: first with every action ended at once
  // after its start (the smaller space), then over snap actions (which can also overlap
  // actions that must overlap); each guided first by the temporal relaxed plan (an idle
  // agent's actions helpful), then by FF over snap actions with ties broken by makespan.
  struct Kind {
    bool compressed;
    bool time_aware;
    const char* phase;
  };
  static constexpr Kind kKinds[] = {{true, true, "bounded-compressed-search"},
                                    {true, false, "bounded-compressed-search-ff"},
                                    {false, true, "bounded-snap-search"},
                                    {false, false, "bounded-snap-search-ff"}};
  for (const Kind& kind : kKinds) {
    if (kind.compressed && !compressed_plans) continue;
    bool better = true;
    while (better && limits.check_now() == LimitHit::None) {
      SnapSearchOptions options;
      options.epsilon = config.epsilon;
      options.makespan_bound = incumbent.best()->makespan;
      options.owner = owner;
      options.compressed = kind.compressed;
      options.reopen_shorter = true;
      options.time_aware_heuristic = kind.time_aware;
      options.name = kind.phase;
      // Half of what is left: a search that finds nothing leaves time to the next kinds.
      ResourceLimits half = limits_within(limits, half_left(limits.time_limit_seconds(), limits),
                                          half_left(limits.thread_cpu_left(), limits, true));
      const SnapSearchResult r = snap_search(snaps, heuristic, half, options);
      add_statistics(statistics, r);
      nlohmann::json detail = snap_detail(r);
      detail["bound"] = options.makespan_bound;
      std::optional<TemporalPlan> found;
      if (r.end == SnapSearchEnd::Found) found = incumbent.make_plan(r.snaps);
      better = incumbent.record(kind.phase, found, std::move(detail));
      if (better) polish();
    }
  }
}

}  // namespace

nlohmann::json TemporalResult::to_json() const {
  nlohmann::json j = {{"status", status_text(status)},
                      {"expanded", statistics.expanded},
                      {"evaluated", statistics.evaluated},
                      {"generated", statistics.generated},
                      {"search_time_s", statistics.search_time_s},
                      {"peak_memory_kb", peak_rss_bytes() / 1024}};
  if (plan) {
    j["plan_length"] = plan->num_actions();
    j["makespan"] = plan->makespan;
    j["found_by"] = found_by;
  }
  j["phases"] = phases;
  return j;
}

TemporalResult solve_temporal(const sas::TemporalTask& task, const TemporalConfig& config,
                              ResourceLimits& limits) {
  if (!(config.epsilon > 0) || !std::isfinite(config.epsilon))
    throw UsageError(fmt::format("--epsilon must be a positive number (got {})", config.epsilon));
  if (config.snap_heuristic != "ff" && config.snap_heuristic != "temporal")
    throw UsageError(
        fmt::format("unknown snap heuristic '{}' (ff, temporal)", config.snap_heuristic));
  if (config.strategy != "auto" && config.strategy != "snap" && config.strategy != "compressed" &&
      config.strategy != "compiled")
    throw UsageError(fmt::format(
        "unknown temporal strategy '{}' (auto, compressed, compiled, snap)", config.strategy));
  const SnapActions snaps(task);
  if (!config.owner.empty() && static_cast<int>(config.owner.size()) != snaps.num_operators())
    throw InternalError("temporal planner: an owner per operator expected");
  const std::vector<int>* owner = config.owner.empty() ? nullptr : &config.owner;
  Incumbent incumbent(snaps, config.epsilon, owner);
  TemporalResult result;
  SearchStatus failure = SearchStatus::Unsolvable;
  LimitHit hit = LimitHit::None;
  bool compressed_plans = true;

  // The classical planner finds plans and improves their sum of durations briefly; the
  // makespan is this planner's to improve, never LAMA's restarts until the time limit.
  SearchConfig classical_config = config.classical;
  classical_config.anytime = false;
  if (config.strategy == "auto" || config.strategy == "compressed") {
    const CompressedTask compressed = compress(snaps);
    progress("compressed task: {} operators ({} durative actions cannot be compressed)",
             compressed.task.num_operators(), compressed.dropped);
    // "auto" leaves the snap search at least half of a time limit.
    std::optional<double> share;
    if (config.strategy == "auto" && limits.time_limit_seconds())
      share = std::max(0.0, *limits.time_limit_seconds() - limits.elapsed_seconds()) / 2;
    ResourceLimits sub = limits_within(limits, share);
    const SearchResult classical = solve(compressed.task, classical_config, sub);
    nlohmann::json detail = classical.to_json();
    detail.erase("phases");
    std::optional<TemporalPlan> plan;
    if (classical.plan) {
      plan = incumbent.make_plan(expand_compressed(compressed, snaps, classical.plan->operators));
      if (!plan) warning("the compressed plan did not schedule into a valid temporal plan");
    }
    incumbent.record("compressed-search", plan, std::move(detail));
    // Only without dropped actions does "no compressed plan" say anything of the task.
    if (!plan && (compressed.dropped > 0 || classical.status != SearchStatus::Unsolvable))
      failure = SearchStatus::Incomplete;
    if (classical.status == SearchStatus::OutOfMemory) failure = SearchStatus::OutOfMemory;
    if (classical.status == SearchStatus::Unsolvable && compressed.dropped == 0)
      compressed_plans = false;
  }
  if (!incumbent.best() && (config.strategy == "auto" || config.strategy == "compiled") &&
      limits.check_now() == LimitHit::None) {
    // The snaps as a classical task: its plans fit every condition and invariant, and the
    // network then says whether they fit the durations too.
    const SnapCompilation compiled = compile_snaps(snaps);
    std::optional<double> share;
    if (config.strategy == "auto" && limits.time_limit_seconds())
      share = std::max(0.0, *limits.time_limit_seconds() - limits.elapsed_seconds()) / 3;
    ResourceLimits sub = limits_within(limits, share);
    const SearchResult classical = solve(compiled.task, classical_config, sub);
    nlohmann::json detail = classical.to_json();
    detail.erase("phases");
    std::optional<TemporalPlan> plan;
    if (classical.plan) {
      std::vector<int> sequence;
      for (const int op : classical.plan->operators) sequence.push_back(compiled.snap_op[op]);
      plan = incumbent.make_plan(sequence);
      if (!plan) detail["durations"] = "the plan's order does not fit the durations";
    }
    incumbent.record("snap-compiled-search", plan, std::move(detail));
    // Its plans are the snap search's without durations: none means none at all.
    failure = classical.status == SearchStatus::Unsolvable    ? SearchStatus::Unsolvable
              : classical.status == SearchStatus::OutOfMemory ? SearchStatus::OutOfMemory
                                                              : SearchStatus::Incomplete;
  }
  std::optional<TemporalHeuristic> heuristic;
  if (!incumbent.best() && (config.strategy == "auto" || config.strategy == "snap") &&
      (hit = limits.check_now()) == LimitHit::None) {
    heuristic.emplace(snaps);
    SnapSearchOptions options;
    options.epsilon = config.epsilon;
    options.owner = owner;
    options.time_aware_heuristic = config.snap_heuristic == "temporal";
    const SnapSearchResult r = snap_search(snaps, *heuristic, limits, options);
    add_statistics(result.statistics, r);
    std::optional<TemporalPlan> plan;
    if (r.end == SnapSearchEnd::Found) {
      plan = incumbent.make_plan(r.snaps);
      if (!plan) warning("the snap search's plan did not schedule into a valid temporal plan");
    }
    incumbent.record("snap-search", plan, snap_detail(r));
    hit = r.limit;
    // The snap search is complete (but for an action overlapping itself): its verdict.
    failure =
        r.end == SnapSearchEnd::Unsolvable ? SearchStatus::Unsolvable : SearchStatus::Incomplete;
  }
  if (!incumbent.best()) {
    result.status = hit != LimitHit::None ? status_of(hit) : failure;
    result.phases = std::move(incumbent.phases());
    return result;
  }
  if (config.improve && limits.check_now() == LimitHit::None) {
    const double used = limits.thread_cpu_used();
    const std::optional<double> budget =
        config.anytime
            ? std::nullopt
            : std::optional<double>(config.improve_time.value_or(std::max(kMinImproveTime, used)));
    ResourceLimits sub = limits_within(limits, std::nullopt, budget);
    if (!heuristic) heuristic.emplace(snaps);
    improve(snaps, *heuristic, config, sub, incumbent, result.statistics, compressed_plans);
  }
  result.status = SearchStatus::Solved;
  result.plan = incumbent.best();
  result.found_by = incumbent.found_by();
  result.phases = std::move(incumbent.phases());
  return result;
}

}  // namespace mars::planner::temporal
