#include "reactive/agents/agents.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "reactive/agents/team.h"

namespace mars::reactive {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

std::vector<int> agent_operators(const sas::Task& task, const std::string& agent,
                                 const std::vector<std::string>& team) {
  std::vector<int> out;
  const std::string wanted = lower(agent);
  const auto in_team = std::find(team.begin(), team.end(), wanted);
  if (!wanted.empty() && !team.empty() && in_team == team.end())
    throw UsageError(
        fmt::format("agent '{}' is not one of the team ({})", agent, fmt::join(team, ", ")));
  const int index = static_cast<int>(in_team - team.begin());
  for (int op = 0; op < task.num_operators(); ++op) {
    const std::string& name = task.operators[op].name;
    // Alone: `agent` anywhere among the arguments; in a team: the first agent argument.
    if (wanted.empty() ||
        (team.empty() ? operator_owner(name, {wanted}) >= 0 : operator_owner(name, team) == index))
      out.push_back(op);
  }
  // In a team an agent may have nothing to do in a task (a replan that needs none of its
  // actions); alone, an agent without operators is a misspelt name.
  if (!wanted.empty() && out.empty() && team.empty())
    throw UsageError(fmt::format("no operator has the agent '{}' among its arguments", agent));
  return out;
}

}  // namespace mars::reactive
