#include "reactive/team/help_steps.h"

#include <fmt/format.h>

#include <algorithm>

#include "planner/plan.h"
#include "reactive/agents/relaxed_reach.h"
#include "reactive/team/assist.h"
#include "reactive/team/team_json.h"

namespace mars::reactive {

bool runs_in(const sas::Task& task, const std::vector<char>& disabled,
             const std::vector<int>& state, int op) {
  return !disabled[op] && planner::is_applicable(task, state, op);
}

HelpStart help_after_rest(const sas::Task& task, const std::vector<char>& disabled,
                          const std::vector<int>& now, const std::vector<PlanStep>& rest) {
  HelpStart out;
  out.state = now;
  for (const PlanStep& s : rest) {
    const std::string action = planner::pddl_action(task.operators[s.op].name);
    if (!runs_in(task, disabled, out.state, s.op)) {
      out.dropped.push_back({s.step, action, "it cannot run, and the help takes its part"});
      continue;
    }
    out.state = planner::successor(task, out.state, s.op);
    out.before_help.push_back(action);
  }
  return out;
}

HelpRequests choose_requests(const sas::Task& task, const Team& team, const std::string& asker,
                             const std::vector<char>& present, const std::vector<int>& start,
                             const std::vector<sas::Fact>& needed) {
  HelpRequests out;
  std::vector<std::string> atoms;
  for (const sas::Fact& f : needed) atoms.push_back(fact_atom(task, f));
  const auto other = [&](int agent) {
    return agent >= 0 && team.agents[agent] != asker && present[agent];
  };
  // First all the others together, which proves at once when nobody can.
  std::vector<char> others(task.num_operators(), 0);
  for (int op = 0; op < task.num_operators(); ++op) others[op] = other(team.owner[op]);
  const std::vector<char> jointly = relaxed_reachable(task, others, start, needed);
  struct Candidate {
    std::string agent;
    std::vector<char> reaches;
    bool all = true;
  };
  std::vector<Candidate> candidates;
  if (std::any_of(jointly.begin(), jointly.end(), [](char c) { return c != 0; })) {
    for (int a = 0; a < static_cast<int>(team.agents.size()); ++a) {
      if (!other(a)) continue;
      std::vector<char> allowed(task.num_operators(), 0);
      for (int op = 0; op < task.num_operators(); ++op) allowed[op] = team.owner[op] == a;
      Candidate c{team.agents[a], relaxed_reachable(task, allowed, start, needed), true};
      const bool any = std::any_of(c.reaches.begin(), c.reaches.end(), [](char r) { return r; });
      c.all = std::all_of(c.reaches.begin(), c.reaches.end(), [](char r) { return r; });
      if (any) candidates.push_back(std::move(c));
    }
  }
  if (candidates.empty()) {
    out.nobody = fmt::format("nobody can help: no other agent's actions reach {} (relaxed)",
                             fmt::join(atoms, ", "));
    return out;
  }
  for (const Candidate& c : candidates)
    if (c.all) out.requests.push_back({c.agent, atoms, {}});
  out.whole = !out.requests.empty();
  if (out.whole) return out;
  for (std::size_t f = 0; f < needed.size(); ++f) {
    const auto first = std::find_if(candidates.begin(), candidates.end(),
                                    [&](const Candidate& c) { return c.reaches[f] != 0; });
    if (first == candidates.end()) continue;
    const auto asked =
        std::find_if(out.requests.begin(), out.requests.end(),
                     [&](const HelpRequests::Request& r) { return r.helper == first->agent; });
    if (asked != out.requests.end())
      asked->fluents.push_back(atoms[f]);
    else
      out.requests.push_back({first->agent, {atoms[f]}, {}});
  }
  // Who else could give each part, should its helper not.
  for (HelpRequests::Request& r : out.requests)
    for (const Candidate& c : candidates) {
      if (c.agent == r.helper) continue;
      bool all = true;
      for (std::size_t f = 0; f < needed.size(); ++f)
        if (std::find(r.fluents.begin(), r.fluents.end(), atoms[f]) != r.fluents.end())
          all = all && c.reaches[f];
      if (all) r.alternatives.push_back(c.agent);
    }
  return out;
}

std::optional<HelpPaths> combine_answers(const HelpRequests& asked,
                                         const std::vector<HelpAnswerBody>& answers,
                                         std::string& why_not) {
  std::vector<HelpOffer> offers;
  for (const HelpAnswerBody& a : answers)
    offers.push_back({a.answer == HelpVerdict::CanHelp, a.offer && a.offer->rejoins,
                      a.offer ? a.offer->total_cost : -1});
  HelpPaths out;
  const auto take = [&](std::size_t k) {
    if (answers[k].offer) {
      const HelpAnswerBody::Offer& offer = *answers[k].offer;
      out.actions.insert(out.actions.end(), offer.path.begin(), offer.path.end());
      out.with_back.insert(out.with_back.end(), offer.path.begin(), offer.path.end());
      if (offer.rejoins)
        out.with_back.insert(out.with_back.end(), offer.back.begin(), offer.back.end());
    }
    out.helpers.push_back(asked.requests[k].helper);
  };
  if (asked.whole) {
    const int k = choose_helper(offers);
    if (k < 0) {
      why_not =
          "no agent could help: " + (answers.empty() ? std::string() : answers.front().reason);
      return std::nullopt;
    }
    take(static_cast<std::size_t>(k));
    return out;
  }
  for (std::size_t k = 0; k < answers.size(); ++k) {
    if (!offers[k].can_help) {
      why_not = fmt::format("{} cannot help: {}", asked.requests[k].helper, answers[k].reason);
      return std::nullopt;
    }
    take(k);
  }
  return out;
}

std::optional<SplicedPlan> splice_paths(const sas::Task& task, const std::vector<char>& disabled,
                                        const std::vector<int>& now,
                                        const std::vector<PlanStep>& rest,
                                        const std::vector<int>& paths) {
  for (std::size_t at = 0; at <= rest.size(); ++at) {
    std::vector<int> s = now;
    SplicedPlan out;
    const auto run_rest = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        const std::string action = planner::pddl_action(task.operators[rest[k].op].name);
        if (!runs_in(task, disabled, s, rest[k].op)) {
          out.skipped.push_back(
              {rest[k].step, action, "it cannot run after the help, which made it needless"});
          continue;
        }
        s = planner::successor(task, s, rest[k].op);
        out.actions.push_back(action);
      }
    };
    run_rest(0, at);
    const bool paths_run = std::all_of(paths.begin(), paths.end(), [&](int op) {
      if (!runs_in(task, disabled, s, op)) return false;
      s = planner::successor(task, s, op);
      out.actions.push_back(planner::pddl_action(task.operators[op].name));
      return true;
    });
    if (!paths_run) continue;
    run_rest(at, rest.size());
    if (planner::satisfies_goal(task, s)) return out;
  }
  return std::nullopt;
}

}  // namespace mars::reactive
