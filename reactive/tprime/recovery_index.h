// T''s stored recoveries by kernel: for each state t with a recovery, the partial state R(t)
// under which that recovery applies step by step and ends where the kernel it rejoins holds
// (the kernel regressed through the recovery, as kernels are through the plan, conditions
// fixed to the values t's own path has). A state T' does not hold that satisfies R(t) is
// answered by t's recovery without search (the adapted lookup), and the states whose R it
// satisfies are found in a decision tree over the R(t) (reactive/tprime/match_tree.h): a
// few probes, however many states T' holds. `mars extend` stores the tree in the binary T';
// a T' in memory builds it on first use.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "reactive/tprime/match_tree.h"
#include "reactive/tprime/transition_system.h"

namespace mars::reactive {

// The most facts the R(t) of one T' may hold together (the tree grows with them): the
// second situation's seeds first, then the first situation's states, then the rest.
inline constexpr std::size_t kRecoveryIndexFacts = std::size_t{1} << 22;

// The tree over the R(t) of `ts` (its items: T' state ids). Empty for exact matching (a
// state other than s_j never rejoins at s_j).
std::shared_ptr<const MatchTree> build_recovery_index(const TransitionSystem& ts);

// The T' states whose R(t) `state` satisfies, cheapest total (cost_to_go) first.
std::vector<int> recovery_candidates(const TransitionSystem& ts, const MatchTree& index,
                                     std::span<const int> state);

}  // namespace mars::reactive
