#include "reactive/execution/reactive_planner.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"
#include "core/progress.h"
#include "planner/plan.h"
#include "reactive/team/help_steps.h"
#include "reactive/team/team_json.h"

namespace mars::reactive {

namespace {

HelpAnswerBody cannot(const std::string& reason) {
  HelpAnswerBody out;
  out.answer = HelpVerdict::Cannot;
  out.reason = reason;
  return out;
}

}  // namespace

RepairQuery ReactivePlanner::query_now(const RepairContext& ctx) const {
  RepairQuery query;
  query.observation =
      ctx.observations().read(atoms_as_observed(party_.relevant_world()), "the simulated world");
  query.time_limit_s = party_.options.reactive_time_limit_s;
  query.online_budget = party_.search_budget();
  const PlanProgress& progress = party_.plan->progress();
  query.min_rejoin = progress.done_count();
  // Others ahead of the plan's order: rejoin at a kernel of the steps still to run.
  if (!progress.done_first()) query.done = progress.done_flags();
  query.infer_done = false;  // the team's progress says which steps are done
  query.find_help = false;
  for (const std::string& a : party_.distrusted())
    if (const auto op = party_.plan->operator_of(a)) query.excluded_ops.push_back(*op);
  return query;
}

bool ReactivePlanner::announce(RecoveryBy by, const std::vector<std::string>& recovery,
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
    progress("{}: refused its own answer ({}): {}", party_.name(), recovery_by_name(by), why_not);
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
  // Going around a step that did nothing: T', or the online search.
  // A step that is not the first one not done went first (its agent is ahead of the plan's
  // order): the rest then runs without it, in the order the done set allows.
  const PlanProgress& progress = party_.plan->progress();
  if (d.kind == Discrepancy::Kind::NoEffect && d.step >= 0 && !progress.done(d.step)) {
    query.failed_step = d.step + 1;
    if (d.step != progress.done_count() || !progress.done_first())
      query.done = progress.done_flags();
  }
  const RepairAnswer answer = repair(ctx, query);
  expanded_ += answer.expanded;
  if (!back_on_plan(answer)) {
    failure.reason = answer.reason;
    return false;
  }
  const AgentPlan& plan = *party_.plan;
  const int rejoin = rejoin_step(answer);
  const std::vector<std::string> recovery =
      PartyContext::actions_of(ctx.ts().task, answer.recovery);
  if (recovery.empty() && answer.skipped_steps.empty()) {
    // Still on the plan (the kernel holds: nothing the rest needs was lost): go on.
    failure.fixed_by = FixedBy::TPrime;
    return true;
  }
  std::vector<std::string> next = recovery;
  for (int i : answer.rest_steps) next.push_back(plan.step_action(i));
  std::vector<SkippedStep> skipped;
  for (int i : answer.skipped_steps)
    skipped.push_back({i, plan.step_action(i),
                       fmt::format("the recovery reaches the kernel of the steps from step {} on: "
                                   "the plan goes on from there without it",
                                   rejoin + 1)});
  const RecoveryBy by = answer.status == RepairStatus::OnPlan     ? RecoveryBy::OnPlan
                        : answer.status == RepairStatus::Repaired ? RecoveryBy::Repaired
                                                                  : RecoveryBy::RepairedOnline;
  if (!announce(by, recovery, next, rejoin, skipped, {}, failure)) return false;
  failure.fixed_by =
      answer.status == RepairStatus::RepairedOnline ? FixedBy::Online : FixedBy::TPrime;
  return true;
}

std::vector<sas::Fact> ReactivePlanner::fluents_needed(const Discrepancy& d,
                                                       const std::vector<int>& state) const {
  const AgentPlan& plan = *party_.plan;
  const PlanProgress& progress = plan.progress();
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
  return out;
}

bool ReactivePlanner::ask_for_help(Failure& failure, const Discrepancy& d) {
  const AgentOptions& options = party_.options;
  if (options.team.size() < 2 || party_.party.role != Role::Agent) return false;
  AgentPlan& plan = *party_.plan;
  const sas::Task& task = plan.task();
  const Observation now = plan.sense(party_.relevant_world());
  // What may run: no action relying on a static fact observed false, none that keeps doing
  // nothing.
  std::vector<char> disabled = disabled_operators(task, now);
  for (const std::string& a : party_.distrusted())
    if (const auto op = plan.operator_of(a)) disabled[*op] = 1;
  const std::vector<sas::Fact> needed = fluents_needed(d, now.state);
  if (needed.empty()) {
    failure.reason = "nothing another agent could make true would help";
    return false;
  }
  // The steps not done, in plan order (others may be ahead: not always a suffix).
  std::vector<PlanStep> rest;
  for (int i : plan.progress().remaining()) rest.push_back({i, plan.plan().operators[i]});
  // Where the help starts. A fluent a step needs now: from the world as it is. What the
  // agent's remaining steps were to give: once the others' remaining steps have run.
  const bool needed_now = d.kind == Discrepancy::Kind::Link &&
                          std::any_of(needed.begin(), needed.end(), [&](const sas::Fact& f) {
                            for (const CausalLink& l : plan.progress().open_links(d.agent, true))
                              if (l.fact == f && l.consumer == d.step) return true;
                            return false;
                          });
  const HelpStart start =
      needed_now ? HelpStart{now.state, {}, {}} : help_after_rest(task, disabled, now.state, rest);
  const Team& team = plan.team();
  std::vector<char> present(team.agents.size(), 0);
  for (std::size_t a = 0; a < team.agents.size(); ++a)
    present[a] = party_.transport.present(team.agents[a]);
  HelpRequests asked = choose_requests(task, team, party_.name(), present, start.state, needed);
  if (!asked.nobody.empty()) {
    failure.reason = asked.nobody;
    return false;
  }
  const std::vector<std::string> start_atoms =
      needed_now ? party_.relevant_world()
                 : plan.atoms_of_state(start.state, party_.relevant_world());
  // A part its helper cannot give is asked of the next agent that could, so that the split
  // covers every fluent some helper can give.
  std::vector<HelpAnswerBody> answers;
  for (HelpRequests::Request& r : asked.requests) {
    HelpAnswerBody got = ask(r.helper, r.fluents, start_atoms);
    for (const std::string& other : r.alternatives) {
      if (asked.whole || got.answer == HelpVerdict::CanHelp) break;
      HelpAnswerBody again = ask(other, r.fluents, start_atoms);
      if (again.answer != HelpVerdict::CanHelp) continue;
      r.helper = other;
      got = std::move(again);
    }
    answers.push_back(std::move(got));
  }
  const std::optional<HelpPaths> paths = combine_answers(asked, answers, failure.reason);
  if (!paths) return false;
  // The team's plan after the help: the steps that run first and the paths, or the paths put
  // into the steps still to run, or the paths and the asker's own way back from there.
  std::optional<TeamPlan> next;
  if (needed_now) {
    // The help as its helpers run it (their paths, then their ways back onto their part of
    // the plan) first; the paths alone where that does not fit.
    if (paths->with_back != paths->actions)
      next = plan_after_help(paths->with_back, rest, now.state, disabled, failure);
    if (!next) next = plan_after_help(paths->actions, rest, now.state, disabled, failure);
    if (!next) return false;
  } else {
    next = TeamPlan{start.before_help, plan.steps(), start.dropped};
    next->actions.insert(next->actions.end(), paths->actions.begin(), paths->actions.end());
  }
  if (!announce(RecoveryBy::OtherAgent, paths->actions, next->actions, next->resume_step,
                next->skipped, fmt::format("{}", fmt::join(paths->helpers, ",")), failure))
    return false;
  failure.fixed_by = FixedBy::OtherAgent;
  return true;
}

std::optional<ReactivePlanner::TeamPlan> ReactivePlanner::plan_after_help(
    const std::vector<std::string>& paths, const std::vector<PlanStep>& rest,
    const std::vector<int>& now, const std::vector<char>& disabled, Failure& failure) {
  const AgentPlan& plan = *party_.plan;
  std::vector<int> path_ops;
  for (const std::string& a : paths) {
    const auto op = plan.operator_of(a);
    if (!op) {
      failure.reason = "a helper's path has an action the task has not: " + a;
      return std::nullopt;
    }
    path_ops.push_back(*op);
  }
  if (auto spliced = splice_paths(plan.task(), disabled, now, rest, path_ops))
    return TeamPlan{std::move(spliced->actions), plan.steps(), std::move(spliced->skipped)};
  // Nowhere in the plan: the agent's own way back (its T') from where the paths leave the
  // world, in T''s task (its operators are the plan's).
  RepairContext& ctx = party_.repair_context();
  RepairQuery own = query_now(ctx);
  for (int op : path_ops)
    own.observation.state = planner::successor(ctx.ts().task, own.observation.state, op);
  const RepairAnswer back = repair(ctx, own);
  expanded_ += back.expanded;
  if (!back_on_plan(back)) {
    failure.reason = "after the help there is no way back onto the plan: " + back.reason;
    return std::nullopt;
  }
  TeamPlan out{paths, rejoin_step(back), {}};
  for (const std::string& a : PartyContext::actions_of(ctx.ts().task, back.recovery))
    out.actions.push_back(a);
  for (int i : back.skipped_steps)
    out.skipped.push_back(
        {i, plan.step_action(i), "the help and its way back reach the kernel of a later step"});
  for (int i : back.rest_steps) out.actions.push_back(plan.step_action(i));
  return out;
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
      body.answer = HelpVerdict::CanHelp;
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
    AssistRequest asked;
    asked.from = from;
    asked.fluents = request.fluents;
    asked.source = "the help request of " + from;
    // Every party follows the same progress: the helper's way back rejoins at a kernel of
    // the steps still to run.
    if (!party_.plan->progress().done_first()) asked.done = party_.plan->progress().done_flags();
    AssistOptions assist_options;
    assist_options.policy = party_.options.policy;
    assist_options.time_limit_s = party_.options.reactive_time_limit_s;
    assist_options.online_budget = party_.search_budget();
    ResourceLimits search_limits(party_.options.reactive_time_limit_s, std::nullopt);
    const HelperAnswer h = answer_request(asked, input, assist_options, search_limits);
    expanded_ += h.expanded;
    HelpAnswerBody::Offer offer;
    offer.path = PartyContext::actions_of(ctx.ts().task, h.path);
    offer.path_cost = h.path_cost;
    offer.total_cost = h.total_cost;
    offer.rejoins = h.back && back_on_plan(*h.back);
    if (offer.rejoins) {
      offer.back = PartyContext::actions_of(ctx.ts().task, h.back->recovery);
      offer.resume_step = rejoin_step(*h.back);
    }
    body.answer = h.verdict;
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
