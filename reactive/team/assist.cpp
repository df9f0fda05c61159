#include "reactive/team/assist.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/progress.h"
#include "parser/atom_text.h"
#include "planner/bounded_search.h"
#include "planner/plan.h"
#include "reactive/agents/team.h"
#include "reactive/tprime/kernel_distance.h"
#include "reactive/tprime/rejoins.h"

namespace mars::reactive {

Policy parse_policy(const std::string& name) {
  if (name == "always") return Policy::Always;
  if (name == "keep-goals") return Policy::KeepGoals;
  if (name == "never") return Policy::Never;
  throw UsageError(fmt::format("unknown policy '{}': expected always, keep-goals or never", name));
}

const char* policy_name(Policy policy) {
  switch (policy) {
    case Policy::Always:
      return "always";
    case Policy::KeepGoals:
      return "keep-goals";
    case Policy::Never:
      return "never";
  }
  return "?";
}

const char* assist_status_name(AssistStatus status) {
  switch (status) {
    case AssistStatus::Helped:
      return "helped";
    case AssistStatus::NeedsReplan:
      return "needs-replan";
    case AssistStatus::Replanned:
      return "replanned";
  }
  return "?";
}

namespace {

// Every helper's T' must be built on the same task and plan: answers are merged into one
// continuation of one plan.
void check_same_task(const TransitionSystem& a, const TransitionSystem& b,
                     const std::string& file) {
  auto differs = [&] {
    if (a.task.num_variables() != b.task.num_variables() ||
        a.task.num_operators() != b.task.num_operators() || a.plan.operators != b.plan.operators)
      return true;
    for (int v = 0; v < a.task.num_variables(); ++v)
      if (a.task.variables[v].values != b.task.variables[v].values) return true;
    for (int op = 0; op < a.task.num_operators(); ++op)
      if (a.task.operators[op].name != b.task.operators[op].name) return true;
    return false;
  };
  if (differs())
    throw InputError::in_file(
        file,
        "built on another task or plan than the first helper's T': the helpers' T's must "
        "all come from one `mars plan --agents ... --team-dir` run");
}

std::vector<sas::Fact> request_facts(const sas::Task& task, const Team& team, int asker,
                                     const AssistRequest& request) {
  const std::vector<std::string>& fluents = request.fluents;
  auto bad = [&](const std::string& message) {
    return InputError::in_file(request.source, message);
  };
  if (fluents.empty()) throw bad("the request names no fluent to achieve");
  std::vector<sas::Fact> out;
  for (const std::string& text : fluents) {
    const std::string atom = pddl::normalize_atom(text);
    if (atom.empty()) throw bad(fmt::format("fluent '{}' is not one atom \"(pred a b)\"", text));
    std::optional<sas::Fact> found;
    for (int var = 0; var < task.num_variables() && !found; ++var)
      for (int d = 0; d < task.variables[var].domain_size(); ++d)
        if (sas::value_name_to_pddl(task.variables[var].values[d]) == atom)
          found = sas::Fact{var, d};
    if (!found)
      throw bad(fmt::format(
          "fluent '{}' is no value of a state variable of the task (static, unknown, or "
          "irrelevant to the goal): no agent can be asked to change it",
          atom));
    const auto& agents = team.touched_by[found->var];
    const bool asker_touches = std::find(agents.begin(), agents.end(), asker) != agents.end();
    if (!asker_touches || agents.size() < 2)
      throw bad(fmt::format(
          "fluent '{}' is on a variable {} does not share with another agent of the team", atom,
          team.agents[asker]));
    out.push_back(*found);
  }
  return out;
}

struct PathFound {
  bool found = false;
  std::vector<int> ops;
  long long cost = 0;
  long long expanded = 0;
  std::vector<int> end_state;
  std::string why_not;
};

// The space of a helper's search: its allowed operators, h^add of the fluents asked for,
// done at a state holding them all.
struct FluentSpace {
  const RepairContext& ctx;
  const std::vector<char>& allowed;
  const std::vector<sas::Fact>& target;
  std::vector<int> applicable;

  long long estimate(const std::vector<int>& state) {
    return ctx.distance().estimate_facts(state, target);
  }
  bool is_goal(const std::vector<int>& state, int) const { return satisfies(state, target); }
  template <typename Push>
  void completions(const std::vector<int>&, int, Push&&) {}
  template <typename Emit>
  void expand(const std::vector<int>& state, int, Emit&& emit) {
    const sas::Task& task = ctx.ts().task;
    applicable.clear();
    ctx.successors().applicable_operators(state, applicable);
    for (int op : applicable) {
      if (!allowed[op]) continue;
      std::vector<int> next = planner::successor(task, state, op);
      if (next != state) emit(next, op, task.operators[op].cost, -1);
    }
  }
  int tag_of_new(const planner::PackedWord*, int tag) const { return tag; }
};

// Best-first on g + h^add(fluents) with the allowed operators, from `start` to a state
// holding every fact of `target`.
PathFound search_for_fluents(const RepairContext& ctx, const std::vector<int>& start,
                             const std::vector<char>& allowed, const std::vector<sas::Fact>& target,
                             long long budget, ResourceLimits& limits) {
  FluentSpace space{ctx, allowed, target, {}};
  planner::BoundedSearchOptions options;
  options.max_expansions = budget;
  options.limits = &limits;
  options.tie = planner::BoundedSearchOptions::Tie::HighG;
  planner::BoundedSearch<FluentSpace> search(*ctx.ts().packer, space, options);
  const planner::SearchEnd end = search.run(start);
  PathFound out;
  out.expanded = search.expanded();
  switch (end) {
    case planner::SearchEnd::Found:
      out.found = true;
      out.ops = search.path_to(search.found_node());
      out.cost = search.nodes()[search.found_node()].g;
      search.state(search.found_node(), out.end_state);
      break;
    case planner::SearchEnd::Budget:
      out.why_not = fmt::format("no path within {} expansions", budget);
      break;
    case planner::SearchEnd::Limit:
      out.why_not = "the time or memory limit was reached";
      break;
    case planner::SearchEnd::Exhausted:
      out.why_not = "no state holding the fluents is reachable with its actions";
      break;
  }
  return out;
}

// The goals the helper's own steps achieve in the plan (the last writer of the goal's
// variable is its step).
std::vector<sas::Fact> own_goals(const TransitionSystem& ts, const Team& team, int agent) {
  std::vector<sas::Fact> out;
  for (const sas::Fact& g : ts.task.goal) {
    int last = -1;
    for (int i = 0; i < ts.plan_length(); ++i)
      for (const sas::Effect& e : ts.task.operators[ts.plan.operators[i]].effects)
        if (e.var == g.var) last = i;
    if (last >= 0 && team.owner[ts.plan.operators[last]] == agent) out.push_back(g);
  }
  return out;
}

// The steps done once the helper has run `path`: `done`, and each of the helper's steps
// still to run that the path ran (the first such step of its operator, in plan order), as
// long as the plan's order allows that set; else `done` as given. Empty stays empty.
std::vector<char> done_after_path(const TransitionSystem& ts, const std::vector<char>& done,
                                  const std::vector<int>& path) {
  if (done.empty() || static_cast<int>(done.size()) != ts.plan_length()) return done;
  std::vector<char> after = done;
  for (int op : path)
    for (int i = 0; i < ts.plan_length(); ++i)
      if (!after[i] && ts.plan.operators[i] == op) {
        after[i] = 1;
        break;
      }
  if (after == done) return done;
  try {
    (void)Rejoins::of_done(ts, after);
    return after;
  } catch (const UsageError&) {
    return done;  // the path ran a step out of the plan's order: it is not that step
  }
}

HelperAnswer answer_of(const HelperInput& helper, const Team& team,
                       const std::vector<sas::Fact>& target, const std::vector<char>& done,
                       const AssistOptions& options, ResourceLimits& limits) {
  const RepairContext& ctx = *helper.context;
  const TransitionSystem& ts = ctx.ts();
  Timer timer;
  const double cpu_start = thread_cpu_seconds();
  HelperAnswer out;
  out.agent = ts.options.agent;
  if (options.policy == Policy::Never) {
    out.verdict = HelpVerdict::WillNot;
    out.reason = "the cooperation policy is never";
    return out;
  }
  if (helper.observation.outside()) {
    out.reason = "its observed state is outside the task: " + helper.observation.inexpressible[0];
    return out;
  }
  std::vector<char> allowed = disabled_operators(ts.task, helper.observation);
  for (char& a : allowed) a = !a;
  std::vector<char> own(ts.task.num_operators(), 0);
  for (int op : ctx.agent_ops()) own[op] = allowed[op];
  const PathFound path =
      search_for_fluents(ctx, helper.observation.state, own, target, options.online_budget, limits);
  out.expanded = path.expanded;
  if (!path.found) {
    out.verdict = HelpVerdict::Cannot;
    out.reason = path.why_not;
    out.seconds = timer.seconds();
    out.cpu_seconds = thread_cpu_seconds() - cpu_start;
    return out;
  }
  out.path = path.ops;
  out.path_cost = path.cost;
  // Its way back: a repair on its own T' from where the path leaves it.
  RepairQuery back_query;
  back_query.observation = helper.observation;
  back_query.observation.state = path.end_state;
  back_query.online_budget = options.online_budget;
  back_query.time_limit_s = options.time_limit_s;
  back_query.find_help = false;
  back_query.done = done_after_path(ts, done, path.ops);
  RepairAnswer back = repair(ctx, back_query);
  out.expanded += back.expanded;
  if (back_on_plan(back)) {
    out.verdict = HelpVerdict::CanHelp;
    out.total_cost = out.path_cost + back.recovery_cost + ts.suffix_cost[rejoin_step(back)];
  } else if (options.policy == Policy::KeepGoals) {
    // Not back onto the whole plan (it may wait on the asker's own recovery): does it keep
    // its own goals, those its steps of the plan achieve, within reach?
    const std::vector<sas::Fact> goals = own_goals(ts, team, team.agent_index(ts.options.agent));
    const PathFound keep = goals.empty() ? PathFound{true, {}, 0, 0, path.end_state, {}}
                                         : search_for_fluents(ctx, path.end_state, own, goals,
                                                              options.online_budget, limits);
    if (keep.found) {
      out.verdict = HelpVerdict::CanHelp;
      out.total_cost = out.path_cost + keep.cost;
      out.reason = fmt::format(
          "does not rejoin the team's plan by itself ({}), but its own goals stay reachable "
          "(cost {})",
          back.reason, keep.cost);
    } else {
      out.verdict = HelpVerdict::WillNot;
      out.reason = "after helping its own goals would not stay reachable (" + keep.why_not + ")";
    }
  } else {
    out.verdict = HelpVerdict::CanHelp;
    out.total_cost = out.path_cost;
    out.reason = "helps without a way back onto the team's plan (" + back.reason + ")";
  }
  out.back = std::move(back);
  out.seconds = timer.seconds();
  out.cpu_seconds = thread_cpu_seconds() - cpu_start;
  return out;
}

std::vector<std::string> continuation_of(const TransitionSystem& ts, const HelperAnswer& h) {
  auto action = [&](int op) { return planner::pddl_action(ts.task.operators[op].name); };
  std::vector<std::string> out;
  for (int op : h.path) out.push_back(action(op));
  if (!h.back || !back_on_plan(*h.back)) return out;
  for (int op : h.back->recovery) out.push_back(action(op));
  for (int i : h.back->rest_steps) out.push_back(action(ts.plan.operators[i]));
  return out;
}

}  // namespace

HelperAnswer answer_request(const AssistRequest& request, const HelperInput& helper,
                            const AssistOptions& options, ResourceLimits& limits) {
  const TransitionSystem& ts = helper.context->ts();
  const Team& team = helper.context->team();
  HelperAnswer out;
  out.agent = ts.options.agent;
  const int asker = team.agent_index(request.from);
  if (asker < 0 || ts.options.agent.empty() || asker == team.agent_index(ts.options.agent)) {
    out.reason = fmt::format("'{}' is not another agent of {}'s team", request.from, out.agent);
    return out;
  }
  try {
    return answer_of(helper, team, request_facts(ts.task, team, asker, request), request.done,
                     options, limits);
  } catch (const InputError& e) {
    out.reason = e.what();
    return out;
  }
}

HelpOffer offer_of(const HelperAnswer& answer) {
  return {answer.verdict == HelpVerdict::CanHelp, answer.back && back_on_plan(*answer.back),
          answer.total_cost};
}

int choose_helper(const std::vector<HelpOffer>& offers) {
  int chosen = -1;
  for (int k = 0; k < static_cast<int>(offers.size()); ++k) {
    const HelpOffer& h = offers[k];
    if (!h.can_help) continue;
    const bool better =
        chosen < 0 || (h.rejoins && !offers[chosen].rejoins) ||
        (h.rejoins == offers[chosen].rejoins && h.total_cost < offers[chosen].total_cost);
    if (better) chosen = k;
  }
  return chosen;
}

AssistAnswer assist(const AssistRequest& request, const std::vector<HelperInput>& helpers,
                    const AssistOptions& options, ResourceLimits& limits) {
  if (helpers.empty()) throw UsageError("give the helpers' T' files (--helper TS)");
  const TransitionSystem& first = helpers[0].context->ts();
  if (first.options.team.empty())
    throw InputError::in_file(
        helpers[0].file,
        "not built on a team plan file (`mars plan --agents ... --team-dir DIR`, then "
        "`mars extend DIR/AGENT.json`)");
  const Team& team = helpers[0].context->team();
  const int asker = team.agent_index(request.from);
  if (asker < 0)
    throw UsageError(fmt::format("the asking agent '{}' is not one of the team ({})", request.from,
                                 fmt::join(team.agents, ", ")));
  for (const HelperInput& h : helpers) {
    const TransitionSystem& ts = h.context->ts();
    if (ts.options.agent.empty())
      throw InputError::in_file(h.file,
                                "this T' belongs to no agent: build it from DIR/AGENT.json");
    check_same_task(first, ts, h.file);
    if (team.agent_index(ts.options.agent) == asker)
      throw UsageError(
          fmt::format("'{}' cannot help itself: give the other agents' T's", request.from));
  }
  AssistAnswer out;
  if (!request.nobody_can_help) {
    const std::vector<sas::Fact> target = request_facts(first.task, team, asker, request);
    for (const HelperInput& h : helpers)
      out.helpers.push_back(answer_of(h, team, target, request.done, options, limits));
  }
  std::vector<HelpOffer> offers;
  for (const HelperAnswer& h : out.helpers) offers.push_back(offer_of(h));
  out.chosen = choose_helper(offers);
  if (out.chosen >= 0) {
    const HelperAnswer& chosen = out.helpers[out.chosen];
    out.status = AssistStatus::Helped;
    out.continuation = continuation_of(helpers[out.chosen].context->ts(), chosen);
    out.complete = chosen.back && back_on_plan(*chosen.back);
    return out;
  }
  out.status = AssistStatus::NeedsReplan;
  out.reason = request.nobody_can_help
                   ? "the asking agent's repair proved that no other agent can help (relaxed)"
                   : "no agent can or will achieve the fluents";
  return out;
}

}  // namespace mars::reactive
