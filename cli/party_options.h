// The options of the parties of `mars simulate` and `mars agent`, which must agree on them.
// Only the commands that run parties include this: it brings in the execution room.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "reactive/agents/team.h"
#include "reactive/execution/agent_options.h"
#include "sas/load.h"

namespace mars::cli {

// The parties of `mars simulate` and `mars agent` (which must agree on them): the team,
// its composition, the strategy, the helpers' policy, the wait for each help answer.
struct PartyFlags {
  reactive::AgentSpec agents;
  std::string composition = "parties";
  std::string strategy = "paper";
  std::string policy = "keep-goals";
  double help_timeout_s = 10;
  double reactive_time_limit_s = 1;
  double plan_time_limit_s = 30;
};
void add_party_options(CLI::App& sub, PartyFlags& flags);
// The team resolved against the PDDL (a name that is no object: exit 36).
reactive::AgentOptions party_options(const PartyFlags& flags, const sas::PddlText& pddl);

// Where `mars simulate --broker` and `mars agent` meet: mqtt://HOST:PORT and the team's
// topic name.
struct BrokerFlags {
  std::string url;
  std::string team = "mars";
};

}  // namespace mars::cli
