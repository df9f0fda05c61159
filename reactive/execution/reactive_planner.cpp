#include "reactive/execution/reactive_planner.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/agents/relaxed_reach.h"
#include "reactive/team/team_json.h"

namespace mars::reactive {

namespace {

HelpAnswerBody cannot(const std::string& reason) {
  HelpAnswerBody out;
  out.answer = verdict_name(HelpVerdict::Cannot);
  out.reason = reason;
  return out;
}

// The steps from `first` on, as actions.
std::vector<std::string> steps_from(const AgentPlan& plan, int first) {
  std::vector<std::string> out;
  for (int i = std::max(0, first); i < plan.steps(); ++i) out.push_back(plan.step_action(i));
  return out;
}

}  // namespace

RepairQuery ReactivePlanner::query_now(const RepairContext& ctx) const {
  RepairQuery query;
  query.observation =
      ctx.observations().read(atoms_as_observed(party_.relevant_world()), "the simulated world");
  query.time_limit_s = party_.options.reactive_time_limit_s;
  query.online_budget = party_.search_budget();
  query.min_rejoin = party_.plan->progress().done_count();
  query.find_help = false;
  for (const std::string& a : party_.distrusted())
    if (const auto op = party_.plan->operator_of(a)) query.excluded_ops.push_back(*op);
  return query;
}

bool ReactivePlanner::announce(const std::string& by, const std::vector<std::string>& recovery,
                               const std::vector<std::string>& plan, int resume_step,
                               const std::vector<SkippedStep>& skipped, const std::string& helper,
                               Failure& failure) {
  // The answer must agree with the world: the new plan runs from the world as sensed and
  // reaches the goal (in the task; every party checks it again when it takes it).
  const std::vector<std::string> world = party_.relevant_world();
  const Observation now = party_.plan->sense(world);
  std::string why_not;
  auto next = party_.plan->rebased(now.state, plan, why_not);
  if (next) {
    // Static facts observed false rule out the steps that rely on them.
    const std::vector<char> disabled = disabled_operators(next->task(), now);
    std::vector<int> state = now.state;
    for (int op : next->plan().operators) {
      if (disabled[op]) why_not = next->action(op) + " relies on a static fact observed false";
      state = planner::successor(next->task(), state, op);
    }
    if (why_not.empty() && !planner::satisfies_goal(next->task(), state))
      why_not = "it does not reach the goal";
    if (!why_not.empty()) next.reset();
  }
  if (!next) {
    failure.reason = "the way back does not hold in the world: " + why_not;
    progress("{}: refused its own answer ({}): {}", party_.name(), by, why_not);
    return false;
  }
  RecoveryBody body{by, recovery, resume_step, helper, plan, world, skipped};
  party_.send(MessageKind::Recovery, "all", body);
  party_.take_plan(std::move(*next));
  return true;
}

bool ReactivePlanner::go_around(Failure& failure, const Discrepancy& d) {
  RepairContext& ctx = party_.repair_context();
  RepairQuery query = query_now(ctx);
  const int done = query.min_rejoin;
  // Going around a step that did nothing (the first one not done): T', or the online search.
  if (d.kind == Discrepancy::Kind::NoEffect && d.step == done) query.failed_step = d.step + 1;
  const RepairAnswer answer = repair(ctx, query);
  expanded_ += answer.expanded;
  if (!back_on_plan(answer)) {
    failure.reason = answer.reason;
    return false;
  }
  const AgentPlan& plan = *party_.plan;
  const int rejoin = rejoin_step(answer);
  const std::vector<std::string> recovery =
      PartyContext::actions_of(ctx.ts().task(), answer.recovery);
  if (recovery.empty() && rejoin == done) {
    // Still on the plan (the kernel holds: nothing the rest needs was lost): go on.
    failure.fixed_by = FixedBy::TPrime;
    return true;
  }
  std::vector<std::string> next = recovery;
  for (const std::string& a : steps_from(plan, rejoin)) next.push_back(a);
  std::vector<SkippedStep> skipped;
  for (int i = done; i < rejoin; ++i)
    skipped.push_back({i, plan.step_action(i),
                       fmt::format("the recovery reaches the kernel of step {}: the plan goes on "
                                   "from there without it",
                                   rejoin)});
  if (!announce(status_name(answer.status), recovery, next, rejoin, skipped, {}, failure))
    return false;
  failure.fixed_by =
      answer.status == RepairStatus::RepairedOnline ? FixedBy::Online : FixedBy::TPrime;
  return true;
}

std::vector<sas::Fact> ReactivePlanner::fluents_needed(const Discrepancy& d,
                                                       const std::vector<int>& state) const {
  const AgentPlan& plan = *party_.plan;
  const PlanProgress& progress = plan.progress();
  const sas::Task& task = plan.task();
  std::vector<sas::Fact> out;
  const auto add = [&](const sas::Fact& f) {
    if (state[f.var] == f.value) return;
    for (const sas::Fact& g : out)
      if (g == f) return;
    out.push_back(f);
  };
  // The broken link: the fact its consumer needs.
  if (d.kind == Discrepancy::Kind::Link)
    for (const CausalLink& link : progress.open_links(d.agent, true))
      if (state[link.fact.var] != link.fact.value && link.consumer == d.step) add(link.fact);
  if (!out.empty()) return out;
  // What its remaining steps were to give: the goals they achieve, and what other agents'
  // steps consume from them.
  for (const CausalLink& link : progress.schedule().links) {
    if (link.producer == kInitialState || progress.done(link.producer)) continue;
    if (progress.agent_of_step(link.producer) != d.agent) continue;
    if (link.consumer == kGoal ||
        (!progress.done(link.consumer) && progress.agent_of_step(link.consumer) != d.agent))
      add(link.fact);
  }
  (void)task;
  return out;
}

bool ReactivePlanner::ask_for_help(Failure& failure, const Discrepancy& d) {
  const AgentOptions& options = party_.options;
  if (options.team.size() < 2 || party_.party.role != Role::Agent) return false;
  AgentPlan& plan = *party_.plan;
  const sas::Task& task = plan.task();
  const Observation now = plan.sense(party_.relevant_world());
  std::vector<char> disabled = disabled_operators(task, now);
  for (const std::string& a : party_.distrusted())
    if (const auto op = plan.operator_of(a)) disabled[*op] = 1;
  // Whether `op` can run in `state`: applicable, no static fact it relies on is false, and
  // it is not an action that keeps doing nothing.
  const auto runs = [&](const std::vector<int>& state, int op) {
    return !disabled[op] && planner::is_applicable(task, state, op);
  };
  const std::vector<sas::Fact> needed = fluents_needed(d, now.state);
  if (needed.empty()) {
    failure.reason = "nothing another agent could make true would help";
    return false;
  }
  // Where the help starts. A fluent a step needs now: from the world as it is. What the
  // agent's remaining steps were to give: once the others' remaining steps have run (those
  // of its own that cannot run drop out), so the helper keeps its own plan first.
  const bool needed_now = d.kind == Discrepancy::Kind::Link &&
                          std::any_of(needed.begin(), needed.end(), [&](const sas::Fact& f) {
                            for (const CausalLink& l : plan.progress().open_links(d.agent, true))
                              if (l.fact == f && l.consumer == d.step) return true;
                            return false;
                          });
  const int done = plan.progress().done_count();
  std::vector<int> start = now.state;
  std::vector<std::string> before_help;  // the steps that run first
  std::vector<SkippedStep> dropped;
  if (!needed_now) {
    for (int i = done; i < plan.steps(); ++i) {
      const int op = plan.plan().operators[i];
      if (!runs(start, op)) {
        dropped.push_back({i, plan.step_action(i), "it cannot run, and the help takes its part"});
        continue;
      }
      start = planner::successor(task, start, op);
      before_help.push_back(plan.step_action(i));
    }
  }
  const std::vector<std::string> start_atoms =
      needed_now ? party_.relevant_world() : plan.atoms_of_state(start, party_.relevant_world());
  // Who could make which fluent true (relaxed, with its own actions from where help starts);
  // first all the others together, which proves at once when nobody can.
  const Team& team = plan.team();
  {
    std::vector<char> others(task.num_operators(), 0);
    for (int op = 0; op < task.num_operators(); ++op)
      others[op] = team.owner[op] >= 0 && team.agents[team.owner[op]] != party_.name() &&
                   party_.transport.present(team.agents[team.owner[op]]);
    const std::vector<char> jointly = relaxed_reachable(task, others, start, needed);
    if (std::none_of(jointly.begin(), jointly.end(), [](char c) { return c != 0; })) {
      std::vector<std::string> atoms;
      for (const sas::Fact& f : needed) atoms.push_back(fact_atom(task, f));
      failure.reason = fmt::format("nobody can help: no other agent's actions reach {} (relaxed)",
                                   fmt::join(atoms, ", "));
      return false;
    }
  }
  struct Candidate {
    std::string agent;
    std::vector<char> reaches;
    bool all = false;
  };
  std::vector<Candidate> candidates;
  std::vector<char> someone(needed.size(), 0);
  for (std::size_t a = 0; a < team.agents.size(); ++a) {
    const std::string& other = team.agents[a];
    if (other == party_.name() || !party_.transport.present(other)) continue;
    std::vector<char> allowed(task.num_operators(), 0);
    for (int op = 0; op < task.num_operators(); ++op)
      allowed[op] = team.owner[op] == static_cast<int>(a);
    Candidate c{other, relaxed_reachable(task, allowed, start, needed), true};
    bool any = false;
    for (std::size_t f = 0; f < needed.size(); ++f) {
      c.all = c.all && c.reaches[f];
      any = any || c.reaches[f];
      someone[f] = someone[f] || c.reaches[f];
    }
    if (any) candidates.push_back(std::move(c));
  }
  std::vector<std::string> atoms;
  for (const sas::Fact& f : needed) atoms.push_back(fact_atom(task, f));
  if (candidates.empty()) {
    failure.reason = fmt::format("nobody can help: no other agent's actions reach {} (relaxed)",
                                 fmt::join(atoms, ", "));
    return false;
  }
  // One helper for all the fluents when some can (the cheapest of those that answer), else
  // each fluent to the first agent that can make it true.
  std::vector<std::pair<std::string, std::vector<std::string>>> requests;
  bool whole = false;
  for (const Candidate& c : candidates)
    if (c.all) {
      requests.push_back({c.agent, atoms});
      whole = true;
    }
  if (!whole) {
    for (std::size_t f = 0; f < needed.size(); ++f) {
      if (!someone[f]) continue;
      for (const Candidate& c : candidates)
        if (c.reaches[f]) {
          bool merged = false;
          for (auto& [agent, fluents] : requests)
            if (agent == c.agent) {
              fluents.push_back(atoms[f]);
              merged = true;
            }
          if (!merged) requests.push_back({c.agent, {atoms[f]}});
          break;
        }
    }
  }
  std::vector<HelpAnswerBody> answers;
  std::vector<HelpOffer> offers;
  for (const auto& [helper, fluents] : requests) {
    HelpAnswerBody got = ask(helper, fluents, start_atoms);
    offers.push_back({got.answer == verdict_name(HelpVerdict::CanHelp),
                      got.offer && got.offer->rejoins, got.offer ? got.offer->total_cost : -1});
    answers.push_back(std::move(got));
  }
  // The helpers' paths: the cheapest one when one helper can do all, else every part.
  std::vector<std::string> paths, helpers;
  if (whole) {
    const int k = choose_helper(offers);
    if (k < 0) {
      failure.reason = "no agent could help: " + answers.front().reason;
      return false;
    }
    paths = answers[k].offer->path;
    helpers.push_back(requests[k].first);
  } else {
    for (std::size_t k = 0; k < answers.size(); ++k) {
      if (!offers[k].can_help) {
        failure.reason = fmt::format("{} cannot help: {}", requests[k].first, answers[k].reason);
        return false;
      }
      for (const std::string& a : answers[k].offer->path) paths.push_back(a);
      helpers.push_back(requests[k].first);
    }
  }
  const std::string helper_names = fmt::format("{}", fmt::join(helpers, ","));
  if (!needed_now) {
    std::vector<std::string> next = before_help;
    for (const std::string& a : paths) next.push_back(a);
    if (!announce("other-agent", paths, next, plan.steps(), dropped, helper_names, failure))
      return false;
    failure.fixed_by = FixedBy::OtherAgent;
    return true;
  }
  // The team's plan after the help: the steps still to run with the helpers' paths put in
  // at the earliest place from which the plan reaches the goal (the steps the help made
  // needless, which can no longer run, drop out), or else the paths first and the asker's
  // own way back from where they leave it.
  std::vector<int> rest;
  for (int i = done; i < plan.steps(); ++i) rest.push_back(i);
  for (const std::string& a : paths) {
    const auto op = plan.operator_of(a);
    if (!op) {
      failure.reason = "a helper's path has an action the task has not: " + a;
      return false;
    }
  }
  for (std::size_t at = 0; at <= rest.size(); ++at) {
    std::vector<int> s = now.state;
    std::vector<std::string> next;
    std::vector<SkippedStep> skipped;
    bool paths_run = true;
    const auto run_rest = [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        const int op = plan.plan().operators[rest[k]];
        if (!runs(s, op)) {
          skipped.push_back({rest[k], plan.step_action(rest[k]),
                             "it cannot run after the help, which made it needless"});
          continue;
        }
        s = planner::successor(task, s, op);
        next.push_back(plan.step_action(rest[k]));
      }
    };
    run_rest(0, at);
    for (const std::string& a : paths) {
      const int op = *plan.operator_of(a);
      if (!runs(s, op)) {
        paths_run = false;
        break;
      }
      s = planner::successor(task, s, op);
      next.push_back(a);
    }
    if (!paths_run) continue;
    run_rest(at, rest.size());
    if (!planner::satisfies_goal(task, s)) continue;
    if (!announce("other-agent", paths, next, plan.steps(), skipped, helper_names, failure))
      return false;
    failure.fixed_by = FixedBy::OtherAgent;
    return true;
  }
  std::vector<std::string> next;
  std::vector<SkippedStep> skipped;
  RepairContext& ctx = party_.repair_context();
  RepairQuery own = query_now(ctx);
  // Where the help leaves the world, in T''s task (its operators are the plan's).
  for (const std::string& a : paths)
    own.observation.state =
        planner::successor(ctx.ts().task(), own.observation.state, *plan.operator_of(a));
  const RepairAnswer back = repair(ctx, own);
  expanded_ += back.expanded;
  if (!back_on_plan(back)) {
    failure.reason = "after the help there is no way back onto the plan: " + back.reason;
    return false;
  }
  next = paths;
  for (const std::string& a : PartyContext::actions_of(ctx.ts().task(), back.recovery))
    next.push_back(a);
  const int rejoin = rejoin_step(back);
  skipped.clear();
  for (int i = done; i < rejoin; ++i)
    skipped.push_back(
        {i, plan.step_action(i), "the help and its way back reach the kernel of a later step"});
  for (const std::string& a : steps_from(plan, rejoin)) next.push_back(a);
  if (!announce("other-agent", paths, next, rejoin, skipped, helper_names, failure)) return false;
  failure.fixed_by = FixedBy::OtherAgent;
  return true;
}

HelpAnswerBody ReactivePlanner::ask(const std::string& helper,
                                    const std::vector<std::string>& fluents,
                                    const std::vector<std::string>& state) {
  if (!party_.transport.present(helper)) return cannot("not there (its presence is lost)");
  const std::string request = fmt::format("{}/{}", party_.name(), ++help_requests_);
  party_.send(MessageKind::HelpRequest, helper, HelpRequestBody{request, fluents, state});
  const auto deadline = std::chrono::steady_clock::now() + party_.options.help_timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    auto m = left.count() > 0 ? party_.transport.receive(party_.name(), left) : std::nullopt;
    if (!m) {
      progress("{}: {} did not answer help request {}", party_.name(), helper, request);
      return cannot(fmt::format("no answer within {} ms", party_.options.help_timeout.count()));
    }
    if (m->kind != MessageKind::HelpAnswer) {
      party_.backlog.push_back(std::move(*m));
      continue;
    }
    try {
      HelpAnswerBody answer = read_help_answer(*m);
      if (answer.request == request) return answer;
    } catch (const InputError& e) {
      progress("{}: ignored {} {} from {}: {}", party_.name(), message_kind_name(m->kind), m->id,
               m->from, e.what());
    }
    // The answer to a request that timed out, or one it cannot read.
  }
}

bool ReactivePlanner::answer_from_plan(const HelpRequestBody& request, HelpAnswerBody& body) {
  // The fluents lie on its own plan: its next steps make them true from the asker's world.
  AgentPlan& plan = *party_.plan;
  const int own = plan.agent_index(party_.name());
  const Observation seen = plan.sense(request.state);
  if (own < 0 || seen.outside()) return false;
  std::vector<sas::Fact> wanted;
  for (const std::string& atom : request.fluents) {
    bool found = false;
    for (int var = 0; var < plan.task().num_variables() && !found; ++var)
      for (int d = 0; d < static_cast<int>(plan.task().variables[var].values.size()); ++d)
        if (fact_atom(plan.task(), {var, d}) == atom) {
          wanted.push_back({var, d});
          found = true;
          break;
        }
    if (!found) return false;
  }
  std::vector<int> state = seen.state;
  const std::vector<char> disabled = disabled_operators(plan.task(), seen);
  HelpAnswerBody::Offer offer;
  for (int step : plan.progress().remaining()) {
    if (plan.progress().agent_of_step(step) != own) continue;
    const int op = plan.plan().operators[step];
    if (disabled[op] || !planner::is_applicable(plan.task(), state, op)) return false;
    state = planner::successor(plan.task(), state, op);
    offer.path.push_back(plan.step_action(step));
    offer.path_cost += plan.task().operators[op].cost;
    if (satisfies(state, wanted)) {
      offer.total_cost = offer.path_cost;
      offer.rejoins = true;
      body.answer = verdict_name(HelpVerdict::CanHelp);
      body.reason = "the fluents lie on its own plan";
      body.offer = std::move(offer);
      return true;
    }
  }
  return false;
}

void ReactivePlanner::answer_help(const HelpRequestBody& request, const std::string& from) {
  HelpAnswerBody body;
  body.request = request.request;
  try {
    if (!party_.plan || party_.options.strategy != Strategy::Paper)
      throw UsageError("it has no T' (the replanning baseline)");
    if (answer_from_plan(request, body)) {
      party_.send(MessageKind::HelpAnswer, from, body);
      return;
    }
    RepairContext& ctx = party_.repair_context();
    HelperInput input{
        &ctx,
        ctx.observations().read(atoms_as_observed(request.state), "the help request of " + from),
        party_.name()};
    AssistRequest asked{from, request.fluents, "the help request of " + from};
    AssistOptions assist_options;
    assist_options.policy = party_.options.policy;
    assist_options.time_limit_s = party_.options.reactive_time_limit_s;
    assist_options.online_budget = party_.search_budget();
    ResourceLimits search_limits(party_.options.reactive_time_limit_s, std::nullopt);
    const HelperAnswer h = answer_request(asked, input, assist_options, search_limits);
    expanded_ += h.expanded;
    HelpAnswerBody::Offer offer;
    offer.path = PartyContext::actions_of(ctx.ts().task(), h.path);
    offer.path_cost = h.path_cost;
    offer.total_cost = h.total_cost;
    offer.rejoins = h.back && back_on_plan(*h.back);
    if (offer.rejoins) {
      offer.back = PartyContext::actions_of(ctx.ts().task(), h.back->recovery);
      offer.resume_step = rejoin_step(*h.back);
    }
    body.answer = verdict_name(h.verdict);
    body.offer = std::move(offer);
    body.reason = h.reason;
    body.time = {{"answer_s", h.seconds}};
  } catch (const Error& e) {
    body = cannot(e.what());
    body.request = request.request;
  }
  party_.send(MessageKind::HelpAnswer, from, body);
}

}  // namespace mars::reactive
