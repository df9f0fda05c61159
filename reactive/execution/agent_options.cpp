#include "reactive/execution/agent_options.h"

#include <fmt/format.h>

#include "core/error.h"

namespace mars::reactive {

Strategy parse_strategy(const std::string& name) {
  if (name == "paper") return Strategy::Paper;
  if (name == "replan") return Strategy::Replan;
  throw UsageError(fmt::format("unknown strategy '{}': expected paper or replan", name));
}

Composition parse_composition(const std::string& name) {
  if (name == "parties") return Composition::Parties;
  if (name == "one-monitor") return Composition::OneMonitor;
  throw UsageError(fmt::format("unknown composition '{}': expected parties or one-monitor", name));
}

const char* composition_name(Composition composition) {
  return composition == Composition::Parties ? "parties" : "one-monitor";
}

const char* role_name(Role role) {
  switch (role) {
    case Role::Agent:
      return "agent";
    case Role::Monitor:
      return "monitor";
    case Role::Executor:
      return "executor";
  }
  return "?";
}

Role parse_role(const std::string& name) {
  for (Role r : {Role::Agent, Role::Monitor, Role::Executor})
    if (name == role_name(r)) return r;
  throw UsageError(fmt::format("unknown role '{}': expected agent, monitor or executor", name));
}

std::vector<Party> parties_of(const AgentOptions& options) {
  std::vector<Party> out;
  if (options.composition == Composition::OneMonitor) {
    if (options.team.empty())
      throw UsageError("one monitor for several executors needs the team (--agents)");
    for (const std::string& a : options.team)
      if (a == kMonitorName || a == kControlName)
        throw UsageError(fmt::format("an agent named '{}' would take the name of a party", a));
    out.push_back({kMonitorName, Role::Monitor});
    for (const std::string& a : options.team) out.push_back({a, Role::Executor});
    return out;
  }
  if (options.team.empty()) return {{"agent", Role::Agent}};
  for (const std::string& a : options.team) {
    if (a == kControlName)
      throw UsageError(fmt::format("an agent named '{}' would take the name of a party", a));
    out.push_back({a, Role::Agent});
  }
  return out;
}

}  // namespace mars::reactive
