// The options of the parties of `mars simulate` and `mars agent`, which must agree on them.
// Only the commands that run parties include this: it brings in the execution room.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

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
  double tprime_budget = 32;
};
void add_party_options(CLI::App& sub, PartyFlags& flags);
// The team resolved against the PDDL (a name that is no object: exit 36).
reactive::AgentOptions party_options(const PartyFlags& flags, const sas::PddlText& pddl);

// Where `mars simulate --broker` and `mars agent` meet: mqtt://HOST:PORT (or mqtts://), the
// team's topic name, and who this party is to the broker: file names only, never a secret
// (docs/messages.md, "Who may talk"); `{name}` in them is the party's name.
struct BrokerFlags {
  std::string url;
  std::string team = "mars";
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string password_file;
};
void add_broker_options(CLI::App& sub, BrokerFlags& flags);
// The same options for a spawned `mars agent` (with the environment's values filled in).
std::vector<std::string> broker_arguments(const BrokerFlags& flags);

}  // namespace mars::cli
