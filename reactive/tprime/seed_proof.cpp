#include "reactive/tprime/seed_proof.h"

namespace mars::reactive {

bool proves_no_recovery(const TransitionSystem& ts, int id, int lo, int hi,
                        const std::vector<char>& agent_mask) {
  if (id < 0 || ts.kind_of(id) != StateKind::Exogenous ||
      static_cast<SeedSearch>(ts.seed_search[id]) != SeedSearch::Exhausted ||
      ts.cost_to_go[id] != kNoPath)
    return false;
  const int i = ts.step[id];
  // The seed's search wanted K_i .. K_n, or K_i and K_{i+1} under `--rejoin next`.
  if (ts.options.rejoin == Rejoin::Next && hi > i + 1) return false;
  for (int j = lo; j < i; ++j)
    if (!agent_mask[ts.plan.operators[j]]) return false;
  return true;
}

}  // namespace mars::reactive
