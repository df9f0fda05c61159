// Invariant synthesis after Helmert (AIJ 2009, "Concise finite-domain representations"):
// lifted candidates ("at most one atom of these predicates is true for each value of the
// invariant parameters") are proposed and refined as in the paper; whether a candidate is
// balanced is decided on the ground operators of the relaxed exploration, which is exact
// for the reachable part of the task. The proven invariants, instantiated, are mutex groups.
#pragma once

#include <vector>

#include "core/limits.h"
#include "sas/ground.h"
#include "sas/lifted.h"

namespace mars::sas::invariants {

struct Part {
  int pred = 0;
  std::vector<int> order;  // argument position of each invariant parameter
  int omitted = -1;        // the counted argument position, -1 when none
  friend bool operator==(const Part&, const Part&) = default;
  friend auto operator<=>(const Part&, const Part&) = default;
};

struct Invariant {
  std::vector<Part> parts;  // sorted, one per predicate
};

struct Result {
  std::vector<Invariant> invariants;
  // Instantiated groups that hold exactly one true atom in the initial state; atom ids into
  // the grounding's table (an atom without counted argument is included even when it is
  // not reachable, as Fast Downward does; such atoms are added to the table).
  std::vector<std::vector<int>> groups;
  long long candidates = 0;
};

Result find_mutex_groups(const lifted::Task& task, ground::Grounding& grounding,
                         ResourceLimits& limits);

}  // namespace mars::sas::invariants
