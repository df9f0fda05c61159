// A team's division of the task (reactive/agents/team.h: who owns each operator, who touches
// each variable, who can achieve each goal) as flat arrays, which `mars extend` stores in a
// binary T', so that a helper's answer reads the team instead of finding every operator's
// owner in its name, and a team is made once per file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reactive/agents/team.h"
#include "reactive/tprime/column.h"

namespace mars::reactive {

struct TeamArrays {
  Column<std::int32_t> owner;  // per operator: an agent, or -1
  // Per variable v: the agents touching it, touched [touched_at[v], touched_at[v + 1]).
  Column<std::int64_t> touched_at;
  Column<std::int32_t> touched;
  // Per goal fact g (the task's order): the agents that can achieve it, the same way.
  Column<std::int64_t> achievers_at;
  Column<std::int32_t> achievers;

  void check_all() const;
};

TeamArrays team_arrays(const Team& team);
// The team of `agents` (lower-case names, the T''s options.team) from its arrays, which must
// be sound (a reader's checks: agents in range, offsets increasing within their lists).
Team team_from_arrays(const TeamArrays& arrays, std::vector<std::string> agents);

}  // namespace mars::reactive
