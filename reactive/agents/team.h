// A team of agents over one SAS+ task (the paper's section 3.2): which agent each operator
// belongs to, which variables two or more agents touch (the shared fluents they may ask
// each other about), and which goals each agent can reach with its own operators.
#pragma once

#include <string>
#include <vector>

#include "sas/pddl_text.h"
#include "sas/task.h"

namespace mars::reactive {

// What the user named on the command line: objects (`--agents rover-a,lander-l`), types
// (`--agent-type rover`), or neither (then the MA-PDDL `:agent` types of the domain).
struct AgentSpec {
  std::vector<std::string> names;
  std::vector<std::string> types;
  bool empty() const { return names.empty() && types.empty(); }
};

// The agents' object names, lower-case, in the problem's declaration order for types and
// in the given order for names. Checked against the PDDL when `pddl` carries it (a name
// that is no object, a type that is not declared or has no objects: UsageError), otherwise
// against the operators' arguments.
std::vector<std::string> resolve_agents(const AgentSpec& spec, const sas::PddlText& pddl,
                                        const sas::Task& task);

// Whether the domain of `pddl` names its agents (MA-PDDL `:agent` parameters): then an
// empty AgentSpec means those agents, not one agent that does everything.
bool domain_names_agents(const sas::PddlText& pddl);

// The agent an operator belongs to: the first of its arguments that is an agent (MA-PDDL
// puts the acting agent first: "communicate-rock-data rover-a lander-l ..." is rover-a's);
// -1 when no argument is.
int operator_owner(const std::string& operator_name, const std::vector<std::string>& agents);

struct Team {
  std::vector<std::string> agents;
  std::vector<int> owner;                    // per operator: index into agents, or -1
  std::vector<std::vector<int>> touched_by;  // per variable: agents reading or writing it
  std::vector<std::vector<int>> achievers;   // per goal fact (task.goal order): agents

  int agent_index(const std::string& name) const;  // -1 when not an agent of the team
  std::vector<int> operators_of(int agent) const;
  std::vector<int> unowned_operators() const;
  // Read (precondition, effect condition) or written by operators of two or more agents.
  std::vector<int> shared_variables() const;
  bool is_shared(int var) const { return touched_by[var].size() >= 2; }
};

Team make_team(const sas::Task& task, std::vector<std::string> agents);

// The atoms a variable's values stand for, "(at rover-a w1)" ..., without the negated and
// <none of those> values: how a shared variable is shown to a user.
std::vector<std::string> variable_atoms(const sas::Task& task, int var);

}  // namespace mars::reactive
