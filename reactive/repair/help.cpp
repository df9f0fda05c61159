#include "reactive/repair/help.h"

#include <algorithm>

#include "planner/plan.h"
#include "reactive/agents/relaxed_reach.h"
#include "reactive/agents/team.h"

namespace mars::reactive {

std::vector<HelpNeeded> help_needed(const TransitionSystem& ts, const std::vector<int>& own_ops,
                                    const std::vector<int>& state,
                                    const std::vector<int>& joint_recovery,
                                    const PartialState& kernel) {
  const sas::Task& task = ts.task();
  std::vector<char> own(task.num_operators(), 0);
  for (int op : own_ops) own[op] = 1;
  // The states along the recovery, to read which conditional effects fire.
  std::vector<std::vector<int>> states{state};
  for (int op : joint_recovery) states.push_back(planner::successor(task, states.back(), op));
  // Regress the kernel through the recovery: `needed` holds the facts still to be made
  // true by an earlier action (or already true in `state`); `for_asker` whether the plan
  // or one of the asking agent's own actions needs it (what another agent needs for its
  // own next action is that agent's business, not a fluent to ask for).
  std::vector<int> needed(task.num_variables(), -1);
  std::vector<char> for_asker(task.num_variables(), 0);
  for (const sas::Fact& f : kernel) {
    needed[f.var] = f.value;
    for_asker[f.var] = 1;
  }
  // Facts the plan itself has another agent achieve are that agent's work, not help.
  std::vector<std::vector<char>> others_job(task.num_variables());
  for (int v = 0; v < task.num_variables(); ++v)
    others_job[v].assign(task.variables[v].domain_size(), 0);
  for (int op : ts.plan.operators)
    if (!own[op])
      for (const sas::Effect& e : task.operators[op].effects) others_job[e.var][e.value] = 1;
  std::vector<HelpNeeded> out;
  for (int k = static_cast<int>(joint_recovery.size()) - 1; k >= 0; --k) {
    const int op = joint_recovery[k];
    const sas::Operator& o = task.operators[op];
    for (const sas::Effect& e : o.effects) {
      if (needed[e.var] != e.value || states[k + 1][e.var] != e.value) continue;
      if (states[k][e.var] == e.value) continue;  // held before: not this action's doing
      // Asked for: made true by another agent, needed by the asker or the plan, and not
      // merely restored (it held when the failure was observed).
      if (!own[op] && for_asker[e.var] && state[e.var] != e.value && !others_job[e.var][e.value])
        out.push_back({sas::value_name_to_pddl(task.variables[e.var].values[e.value]),
                       planner::pddl_action(o.name)});
      needed[e.var] = -1;
    }
    for (const sas::Fact& f : o.preconditions) {
      needed[f.var] = f.value;
      for_asker[f.var] = own[op];
    }
  }
  std::reverse(out.begin(), out.end());
  return out;
}

namespace {

// `wanted` as help entries: those the others' actions reach (relaxed), each with the agents
// whose own actions reach it.
std::vector<HelpNeeded> reachable_by_others(const TransitionSystem& ts,
                                            const std::vector<char>& others,
                                            const std::vector<int>& state,
                                            const std::vector<sas::Fact>& wanted) {
  const sas::Task& task = ts.task();
  std::vector<HelpNeeded> out;
  if (wanted.empty()) return out;
  const std::vector<char> reached = relaxed_reachable(task, others, state, wanted);
  std::vector<int> owner(task.num_operators(), -1);  // found once: it reads the names
  if (std::find(reached.begin(), reached.end(), 1) != reached.end())
    for (int op = 0; op < task.num_operators(); ++op)
      if (others[op]) owner[op] = operator_owner(task.operators[op].name, ts.options.team);
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    if (!reached[k]) continue;
    // Who: the agents among the others whose own actions reach it.
    std::string who;
    for (const std::string& agent : ts.options.team) {
      std::vector<char> theirs(task.num_operators(), 0);
      bool any = false;
      for (int op = 0; op < task.num_operators(); ++op)
        if (others[op] && owner[op] >= 0 && ts.options.team[owner[op]] == agent) {
          theirs[op] = 1;
          any = true;
        }
      if (any && relaxed_reachable(task, theirs, state, {wanted[k]})[0])
        who += (who.empty() ? "" : ", ") + agent;
    }
    out.push_back({sas::value_name_to_pddl(task.variables[wanted[k].var].values[wanted[k].value]),
                   who.empty() ? "the other agents together" : "an action of " + who});
  }
  return out;
}

}  // namespace

std::vector<HelpNeeded> broken_for_help(const TransitionSystem& ts, const PartialState& kernel,
                                        const std::vector<char>& own,
                                        const std::vector<char>& others,
                                        const std::vector<int>& state,
                                        const std::vector<int>& remaining) {
  const TaskView& task = ts.view();
  // What the asker's remaining steps read, and the goal.
  std::vector<char> reads(task.num_variables(), 0);
  for (const sas::Fact& g : task.goal()) reads[g.var] = 1;
  for (int step : remaining)
    if (own[ts.plan.operators[step]])
      for (const sas::Fact& p : task.preconditions(ts.plan.operators[step])) reads[p.var] = 1;
  std::vector<sas::Fact> broken;
  for (const sas::Fact& f : kernel)
    if (state[f.var] != f.value && reads[f.var]) broken.push_back(f);
  return reachable_by_others(ts, others, state, broken);
}

std::vector<HelpNeeded> obligations_for_help(const TransitionSystem& ts,
                                             const std::vector<char>& own,
                                             const std::vector<char>& others,
                                             const std::vector<int>& state,
                                             const std::vector<int>& remaining) {
  const sas::Task& task = ts.task();
  std::vector<sas::Fact> wanted;
  const auto want = [&](const sas::Fact& f) {
    if (state[f.var] == f.value) return;
    for (const sas::Fact& g : wanted)
      if (g == f) return;
    wanted.push_back(f);
  };
  // The last writer of each variable among the remaining steps, as the plan goes.
  std::vector<int> writer(task.num_variables(), -1);
  for (int i : remaining) {
    const sas::Operator& o = task.operators[ts.plan.operators[i]];
    if (!own[ts.plan.operators[i]])
      for (const sas::Fact& p : o.preconditions)
        if (writer[p.var] >= 0 && own[ts.plan.operators[writer[p.var]]]) want(p);
    for (const sas::Effect& e : o.effects) writer[e.var] = i;
  }
  for (const sas::Fact& g : task.goal)
    if (writer[g.var] >= 0 && own[ts.plan.operators[writer[g.var]]]) want(g);
  return reachable_by_others(ts, others, state, wanted);
}

}  // namespace mars::reactive
