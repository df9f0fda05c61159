#include "reactive/execution/reactive_planner.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/progress.h"
#include "planner/plan.h"

namespace mars::reactive {

namespace {

std::optional<int> operator_in(const sas::Task& task, const std::string& action) {
  for (int op = 0; op < task.num_operators(); ++op)
    if (planner::pddl_action(task.operators[op].name) == action) return op;
  return std::nullopt;
}

HelpAnswerBody cannot(const std::string& reason) {
  HelpAnswerBody out;
  out.answer = verdict_name(HelpVerdict::Cannot);
  out.reason = reason;
  return out;
}

}  // namespace

void ReactivePlanner::announce_recovery(const std::string& by,
                                        const std::vector<std::string>& actions, int resume_step,
                                        const std::string& helper) {
  party_.send(MessageKind::Recovery, "all", RecoveryBody{by, actions, resume_step, helper});
  party_.load_queue(actions, resume_step);
}

bool ReactivePlanner::repair(Failure& failure, std::optional<int> failed_step) {
  const AgentOptions& options = party_.options;
  RepairContext& ctx = party_.repair_context();
  RepairQuery query;
  query.observation =
      ctx.observations().read(atoms_as_observed(party_.world), "the simulated world");
  query.failed_step = failed_step;
  query.time_limit_s = options.reactive_time_limit_s;
  if (failed_step) {
    // Going around an action that failed twice: T', or an online search no larger than
    // the one each of T''s seeds had; failing that it is tried again (below) rather than
    // asking anyone.
    query.online_budget = options.extend.seed_budget;
    query.find_help = false;
  }
  RepairAnswer answer = reactive::repair(ctx, query);
  if (failed_step && !back_on_plan(answer)) {
    // No way around the action that did nothing: try it again (the plan from s_{N-1},
    // which T' holds), as an executor would before anyone replans.
    query.failed_step.reset();
    query.online_budget = RepairQuery{}.online_budget;
    query.find_help = true;
    answer = reactive::repair(ctx, query);
  }
  if (back_on_plan(answer)) {
    announce_recovery(status_name(answer.status),
                      PartyContext::actions_of(ctx.ts().task, answer.recovery),
                      rejoin_step(answer));
    failure.fixed_by =
        answer.status == RepairStatus::RepairedOnline ? FixedBy::Online : FixedBy::TPrime;
    return true;
  }
  if (!answer.help.empty() && options.team.size() > 1 && party_.party.role == Role::Agent)
    return ask_for_help(answer, failure);
  return false;
}

HelpAnswerBody ReactivePlanner::ask(const std::string& helper,
                                    const std::vector<std::string>& fluents) {
  if (!party_.transport.present(helper)) return cannot("not there (its presence is lost)");
  const std::string request = fmt::format("{}/{}", party_.name(), ++help_requests_);
  party_.send(MessageKind::HelpRequest, helper, HelpRequestBody{request, fluents, party_.world});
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

bool ReactivePlanner::ask_for_help(const RepairAnswer& answer, Failure& failure) {
  std::vector<std::string> fluents;
  for (const HelpNeeded& h : answer.help) fluents.push_back(h.atom);
  std::vector<std::string> helpers;
  std::vector<HelpAnswerBody> answers;
  std::vector<HelpOffer> offers;
  for (const std::string& other : party_.options.team) {
    if (other == party_.name()) continue;
    HelpAnswerBody got = ask(other, fluents);
    offers.push_back({got.answer == verdict_name(HelpVerdict::CanHelp),
                      got.offer && got.offer->rejoins, got.offer ? got.offer->total_cost : -1});
    helpers.push_back(other);
    answers.push_back(std::move(got));
  }
  const int k = choose_helper(offers);
  if (k < 0) return false;
  const HelpAnswerBody& chosen = answers[k];
  // After the helper's path the asker goes on with its own recovery (the fluents it
  // needed now hold); failing that, the helper's own way back onto the plan.
  std::vector<std::string> actions = chosen.offer ? chosen.offer->path : std::vector<std::string>{};
  RepairContext& ctx = party_.repair_context();
  RepairQuery after;
  after.time_limit_s = party_.options.reactive_time_limit_s;
  after.observation =
      ctx.observations().read(atoms_as_observed(party_.world), "the simulated world");
  for (const std::string& a : actions) {
    const auto op = operator_in(ctx.ts().task, a);
    if (!op) return false;  // a path of actions its task does not have: not to be trusted
    after.observation.state = planner::successor(ctx.ts().task, after.observation.state, *op);
  }
  const RepairAnswer own = reactive::repair(ctx, after);
  int resume = party_.plan->steps();
  if (back_on_plan(own)) {
    for (const std::string& a : PartyContext::actions_of(ctx.ts().task, own.recovery))
      actions.push_back(a);
    resume = rejoin_step(own);
  } else if (offers[k].rejoins) {
    for (const std::string& a : chosen.offer->back) actions.push_back(a);
    resume = chosen.offer->resume_step.value_or(party_.plan->steps());
  }
  announce_recovery("other-agent", actions, resume, helpers[k]);
  failure.fixed_by = FixedBy::OtherAgent;
  return true;
}

void ReactivePlanner::answer_help(const HelpRequestBody& request, const std::string& from) {
  HelpAnswerBody body;
  body.request = request.request;
  try {
    if (!party_.plan || party_.options.strategy != Strategy::Paper)
      throw UsageError("it has no T' (the replanning baseline)");
    RepairContext& ctx = party_.repair_context();
    HelperInput input{
        &ctx,
        ctx.observations().read(atoms_as_observed(request.state), "the help request of " + from),
        party_.name()};
    AssistRequest asked{from, request.fluents, "the help request of " + from};
    AssistOptions assist_options;
    assist_options.policy = party_.options.policy;
    assist_options.time_limit_s = party_.options.reactive_time_limit_s;
    ResourceLimits search_limits(party_.options.reactive_time_limit_s, std::nullopt);
    const HelperAnswer h = answer_request(asked, input, assist_options, search_limits);
    HelpAnswerBody::Offer offer;
    offer.path = PartyContext::actions_of(ctx.ts().task, h.path);
    offer.path_cost = h.path_cost;
    offer.total_cost = h.total_cost;
    offer.rejoins = h.back && back_on_plan(*h.back);
    if (offer.rejoins) {
      offer.back = PartyContext::actions_of(ctx.ts().task, h.back->recovery);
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
