// Forward search over snap actions: a state is the SAS+ state and the set of running
// actions; a start is applicable when its at-start conditions hold and its action does not
// run, an end only for a running action whose at-end conditions hold, and no happening may
// leave a running action's invariant broken. The partial plan behind each state is kept
// consistent by a simple temporal network (partial_plan.h), so an ordering that durations
// forbid is pruned as it is tried, and required concurrency (a fuse mended while a match
// burns) comes out of the search as any other plan does.
//
// Lazy greedy best-first search as lama-first's: successors queued with their parent's h
// and built and evaluated when popped, an all-successors and a preferred-successors queue
// taking turns, the preferred one boosted whenever h improves. The network is checked
// when a successor is popped; the partial plan of the last expanded state is kept and only
// the part that differs is undone and redone, so moving to a sibling or a child is cheap.
#pragma once

#include <limits>
#include <vector>

#include "core/limits.h"
#include "planner/temporal/snap_actions.h"
#include "planner/temporal/temporal_heuristic.h"

namespace mars::planner::temporal {

struct SnapSearchOptions {
  double epsilon = 0.001;
  bool use_preferred = true;
  int boost = 1000;
  // 0: greedy by h; W >= 1: by g + W * h (g in happenings).
  int weight = 0;
  // Greedy: ties on h go to the partial plan of the shorter makespan (as POPF's), not FIFO.
  bool makespan_ties = true;
  // Each action ends at once after its start (the compressed task's plans, searched with
  // their times): a far smaller space where nothing must run while another thing does.
  bool compressed = false;
  // A state met again is searched again when the partial plan reaching it is shorter.
  bool reopen_shorter = false;
  // h from the temporal relaxed plan of the partial plan (makespan_bound.h, relaxed_plan):
  // achievers by their earliest time, so an idle agent's actions are the helpful ones.
  bool time_aware_heuristic = false;
  // Partial plans whose makespan bound (PartialPlan::makespan_bound) reaches this are
  // pruned: an anytime search for a shorter plan than one found.
  double makespan_bound = std::numeric_limits<double>::infinity();
  // With a bound: the relaxed lower bound on the makespan (makespan_bound.h) prunes too.
  bool prune_by_relaxed_bound = true;
  // Per operator its agent or -1 (null: no agents): an agent does one action at a time.
  const std::vector<int>* owner = nullptr;
  // Progress lines on stderr under this name.
  const char* name = "temporal search";
};

enum class SnapSearchEnd { Found, Unsolvable, Exhausted, Limit };

struct SnapSearchResult {
  SnapSearchEnd end = SnapSearchEnd::Exhausted;
  LimitHit limit = LimitHit::None;
  std::vector<int> snaps;  // the happenings in search order, when Found
  long long expanded = 0;
  long long evaluated = 0;
  long long generated = 0;
  long long stn_pruned = 0;    // successors whose orderings or durations were inconsistent
  long long bound_pruned = 0;  // by the partial plan's own bound or the relaxed one
  double seconds = 0;
};

SnapSearchResult snap_search(const SnapActions& snaps, TemporalHeuristic& heuristic,
                             ResourceLimits& limits, const SnapSearchOptions& options);

}  // namespace mars::planner::temporal
